"""Image, Lens, Renderer and render()."""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from . import _layerlens as _core
from ._errors import InputError
from ._transfer import as_tf

_BACKGROUNDS = {
    "black": (0.0, 0.0, 0.0, 1.0),
    "white": (1.0, 1.0, 1.0, 1.0),
    "gray": (0.5, 0.5, 0.5, 1.0),
    "grey": (0.5, 0.5, 0.5, 1.0),
    "transparent": (0.0, 0.0, 0.0, 0.0),
}


class Image(np.ndarray):
    """A rendered frame: a uint8 numpy array of shape (H, W, 4), RGBA, row 0 at the top.

    ``stats`` holds the frame statistics (ms, samples, ...). In Jupyter it shows itself
    (``_repr_png_``); ``save(path)`` writes a PNG.
    """

    stats: dict

    def __array_finalize__(self, obj):
        self.stats = getattr(obj, "stats", {})

    def to_png(self) -> bytes:
        """The image as PNG bytes."""
        with tempfile.TemporaryDirectory(prefix="layerlens-") as d:
            p = os.path.join(d, "image.png")
            self.save(p)
            with open(p, "rb") as f:
                return f.read()

    def save(self, path) -> None:
        """Writes an RGBA PNG (atomically)."""
        a = np.asarray(self)
        if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 4:
            raise ValueError("Image.save: expected uint8 (H, W, 4)")
        _core.write_png(np.ascontiguousarray(a), os.fspath(path))

    def _repr_png_(self) -> bytes:
        return self.to_png()

    def __repr__(self) -> str:
        if self.ndim == 3 and self.shape[2] == 4:
            ms = self.stats.get("ms") if isinstance(self.stats, dict) else None
            t = f", {ms:.1f} ms" if ms is not None else ""
            return f"<layerlens.Image {self.shape[1]}x{self.shape[0]} RGBA{t}>"
        return super().__repr__()


def read_png(path) -> Image:
    """Reads a PNG as an Image (uint8, (H, W, 4))."""
    return _core.read_png(os.fspath(path)).view(Image)


@dataclass
class Lens:
    """A lens: a window on the image (centre x, y and radius r in pixels, x right, y down) that
    shows one layer (band) of the transfer function inside its cone and the whole head around it.

    layer: band name or index (None: the innermost band). mode: 'select' (only the layer),
    'cutaway' (the layers before it removed) or 'xray' (the others at ``xray`` opacity).
    soft: soft border in pixels inside the window. shape: 'circle' or 'rect' (rounded square of
    half width r; ``aspect`` = half height / half width). depth: (a, b) mm along the view from the
    volume centre (negative: nearer), limiting the lens to that slab; None: the whole cone.
    boost: opacity factor of the selected layer.
    """

    x: float
    y: float
    r: float
    layer: Union[str, int, None] = None
    mode: str = "select"
    soft: float = 0.0
    shape: str = "circle"
    aspect: float = 1.0
    depth: Optional[Tuple[float, float]] = None
    boost: float = 1.0
    xray: float = 0.15

    def _params(self, tf: _core.TransferFunction, index: int, focal: float) -> _core._LensParams:
        p = _core._LensParams()
        p.x, p.y, p.r, p.soft = float(self.x), float(self.y), float(self.r), float(self.soft)
        p.shape = self.shape
        p.aspect = float(self.aspect)
        p.corner = 0.25 * p.r
        p.mode = self.mode
        p.boost, p.xray = float(self.boost), float(self.xray)
        if self.layer is None:
            p.band = len(tf.bands) - 1
        else:
            p.band = _core.band_index(tf, str(self.layer))
            if p.band < 0:
                names = "|".join(b.name for b in tf.bands)
                raise InputError(f"lenses[{index}].layer: expected a band of '{tf.name}' ({names} or 0.."
                                 f"{len(tf.bands) - 1}), got '{self.layer}'", "", f"lenses[{index}].layer")
        if self.depth is not None:
            a, b = (float(v) for v in self.depth)
            if not a < b:
                raise InputError(f"lenses[{index}].depth: expected (a, b) mm with a < b", "", f"lenses[{index}].depth")
            p.depth_near, p.depth_far = max(0.0, focal + a), focal + b
            if not p.depth_far > p.depth_near:
                raise InputError(f"lenses[{index}].depth: the range lies behind the camera", "",
                                 f"lenses[{index}].depth")
        return p


def _size(size) -> Tuple[int, int]:
    if isinstance(size, (int, np.integer)):
        return int(size), int(size)
    w, h = size
    return int(w), int(h)


def _background(bg) -> Tuple[float, float, float, float]:
    if isinstance(bg, str):
        if bg not in _BACKGROUNDS:
            raise InputError(f"background: expected {'|'.join(_BACKGROUNDS)} or (r, g, b[, a]) in 0..1, got '{bg}'",
                             "", "background")
        return _BACKGROUNDS[bg]
    c = tuple(float(v) for v in bg)
    if len(c) == 3:
        c = c + (1.0,)
    if len(c) != 4 or not all(0.0 <= v <= 1.0 for v in c):
        raise InputError("background: expected (r, g, b[, a]) in 0..1", "", "background")
    return c


def _clip(clip) -> list:
    planes = []
    for i, p in enumerate(clip):
        try:
            v = [float(x) for x in p]
        except (TypeError, ValueError):
            v = []
        if len(v) not in (3, 4):
            raise InputError(f"clip[{i}]: expected (nx, ny, nz) or (nx, ny, nz, d), got {p!r}", "", f"clip[{i}]")
        planes.append(tuple(v + [0.0] * (4 - len(v))))
    return planes


def _labels(labels) -> str:
    if labels is None:
        return "auto"
    if labels is True:
        return "labels"
    if labels is False:
        return "trilinear"
    return str(labels)


class Renderer:
    """A prepared volume for many frames: the brick grid, gradients and tables are built once and
    kept; changing ``tf`` re-bakes the tables only. The GIL is released while a frame renders, so
    renderers in different Python threads render in parallel; calls on one renderer take turns.

    tf: a TransferFunction, a preset name, a JSON path, or None (ct-head for a CT in HU, the
    automatic TF otherwise). threads: 0 for all cores. simd: 'auto' (LAYERLENS_ISA if set, else the
    best the CPU has), 'scalar', 'avx2', 'avx512'; one the CPU lacks raises InputError.
    """

    def __init__(self, volume: _core.Volume, tf=None, *, threads: int = 0, simd: str = "auto",
                 gradients: str = "precomputed", packets: bool = True) -> None:
        if not isinstance(volume, _core.Volume):
            raise TypeError(f"volume: expected a layerlens.Volume, got {type(volume).__name__} "
                            "(Volume.from_numpy / from_nibabel / layerlens.read make one)")
        self._r = _core._Renderer(volume, as_tf(tf, volume), threads, simd, gradients, packets)

    @property
    def volume(self) -> _core.Volume:
        return self._r.volume

    @property
    def tf(self) -> _core.TransferFunction:
        """The transfer function in data units (a copy: assign a new or edited one to change it)."""
        return self._r.tf

    @tf.setter
    def tf(self, tf) -> None:
        self._r.tf = as_tf(tf, self._r.volume)

    @property
    def threads(self) -> int:
        return self._r.threads

    @property
    def simd(self) -> str:
        return self._r.simd

    def render(self, view: str = "anterior", size=(512, 512), *, azimuth: float = 0.0, elevation: float = 0.0,
               zoom: Optional[float] = None, ortho: bool = False, lenses: Sequence[Lens] = (), context_fade: float = 1.0,
               shading: bool = True, step: float = 0.5, opacity_unit: float = 0.0, background="black",
               jitter: bool = True, skip: bool = True, ert: float = 0.99, phong=None, preintegrated: bool = False,
               downsample: int = 1, labels=None, clip: Sequence[Sequence[float]] = ()) -> Image:
        """Renders one frame; the keywords mean what `layerlens render`'s options mean.

        view: anterior|posterior|left|right|superior|inferior, turned by azimuth / elevation
        degrees. size: (width, height) or N. lenses: up to 4 Lens objects. labels: None (label-aware
        sampling for a disjoint TF such as mri-layers), True (on) or False (plain trilinear).
        clip: up to 3 planes (nx, ny, nz) or (nx, ny, nz, d), as `render --clip`: the plane through
        the volume's centre shifted d mm along the normal (the volume's RAS+ frame), the side the
        normal points to kept. jitter=False gives the CLI's --no-jitter frame bit for bit.
        Returns an Image.
        """
        va = _core._ViewArgs()
        zoom = _core.DEFAULT_ZOOM if zoom is None else zoom  # the CLI's and the viewer's default framing
        va.view, va.azimuth, va.elevation, va.zoom, va.ortho = view, float(azimuth), float(elevation), float(zoom), bool(ortho)
        va.width, va.height = _size(size)
        s = _core._RenderSettings()
        s.shading, s.step, s.opacity_unit = bool(shading), float(step), float(opacity_unit)
        s.background = _background(background)
        s.jitter, s.skip, s.ert, s.preintegrated, s.downsample = bool(jitter), bool(skip), float(ert), bool(preintegrated), int(downsample)
        if phong is not None:
            s.phong = tuple(float(v) for v in phong)
        lenses = list(lenses)
        focal = self._r.focal_depth(va) if any(l.depth is not None for l in lenses) else 0.0
        tf = self._r.tf if lenses else None
        params = [l._params(tf, i, focal) for i, l in enumerate(lenses)]
        px, stats = self._r.render(va, s, params, float(context_fade), _labels(labels), _clip(clip))
        img = px.view(Image)
        img.stats = stats
        return img

    def __repr__(self) -> str:
        return f"<layerlens.Renderer {self.volume!r}, tf '{self.tf.name}', {self.threads} threads, {self.simd}>"


def render(volume: _core.Volume, tf=None, view: str = "anterior", size=(512, 512), lenses: Sequence[Lens] = (),
           shading: bool = True, step: float = 0.5, labels=None, **options) -> Image:
    """One frame of a volume: ``Renderer(volume, tf).render(view, size, ...)``.

    For several frames of one volume keep a Renderer (the preparation is done once).
    Other keywords: see Renderer.render (azimuth, elevation, zoom, ortho, background, jitter, ...)
    and Renderer (threads, simd, gradients, packets).
    """
    ctor = {k: options.pop(k) for k in ("threads", "simd", "gradients", "packets") if k in options}
    r = Renderer(volume, tf, **ctor)
    return r.render(view, size, lenses=lenses, shading=shading, step=step, labels=labels, **options)
