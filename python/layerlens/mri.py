"""layerlens.mri: T1 head MRI -> brain mask, tissues, partial volumes, layered volume.

``run`` is what `layerlens mri` computes, as Volumes on the input's grid (nothing is written);
``evaluate`` scores a mask against a reference.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from . import _layerlens as _core
from ._volume import from_nibabel


def _volume(v, what: str) -> _core.Volume:
    if isinstance(v, _core.Volume):
        return v
    if isinstance(v, (str, os.PathLike)):
        return _core.read(os.fspath(v))
    if hasattr(v, "dataobj") and hasattr(v, "affine"):
        return from_nibabel(v)
    raise TypeError(f"{what}: expected a layerlens.Volume, a path or a nibabel image, got {type(v).__name__}")


@dataclass
class MriResult:
    """The outputs of the chain, each a Volume on the input's grid and geometry.

    mask: brain mask (uint8 0/1). brain: input * mask. seg: tissue labels (1 CSF, 2 GM, 3 WM).
    pve: partial volume fractions by tissue name ("csf", "gm", "wm"; "0".. for other class
    counts). biascorr: bias-corrected input. layers: the layered 12-bit volume (uint16; CSF, GM
    and WM in their own bands: render it with the "mri-layers" preset). info: layers.json as a
    dict. times: (stage, seconds).
    """

    mask: _core.Volume
    brain: _core.Volume
    seg: _core.Volume
    pve: Dict[str, _core.Volume]
    biascorr: _core.Volume
    layers: _core.Volume
    info: dict = field(default_factory=dict)
    times: List[Tuple[str, float]] = field(default_factory=list)
    files: Dict[str, _core.Volume] = field(default_factory=dict)

    def save(self, folder) -> None:
        """Writes the files `layerlens mri` writes (brain_mask.nii.gz, ..., layers.json; no qc.png)."""
        os.makedirs(folder, exist_ok=True)
        for name, vol in self.files.items():
            _core.write(vol, os.path.join(folder, name))
        tmp = os.path.join(folder, "layers.json.tmp")
        with open(tmp, "w") as f:
            json.dump(self.info, f, indent=2)
        os.replace(tmp, os.path.join(folder, "layers.json"))

    def __repr__(self) -> str:
        total = sum(t for _, t in self.times)
        return f"<layerlens.mri.MriResult {', '.join(self.files)} ({total:.1f} s)>"


def run(t1, frac: float = 0.5, skip_extraction: bool = False, progress: Optional[Callable[[str, float], None]] = None,
        *, g: float = 0.0, centre: Optional[Sequence[float]] = None, mask=None, bias: str = "n4", classes: int = 3,
        beta: float = 0.1, iterations: int = 15, threads: int = 0,
        log: Optional[Callable[[str, str], None]] = None) -> MriResult:
    """Runs `layerlens mri` on a T1: a Volume, a path or a nibabel image.

    frac, g, centre: brain extraction (BET's -f, -g, -c; centre in voxels). skip_extraction: the
    input is already a brain (mask = voxels > 0). mask: a brain mask to use instead. bias: 'n4',
    'inloop', 'both' or 'none'. classes, beta, iterations: the segmentation (FAST's -n, -H).
    progress(stage, fraction) and log(level, message) are called from the computation (an
    exception they raise, or Ctrl-C, stops it and is raised here). The GIL is released meanwhile.
    """
    vol = _volume(t1, "t1")
    m = None if mask is None else _volume(mask, "mask")
    name = vol.meta.get("path", "t1")
    c = None if centre is None else tuple(float(x) for x in centre)
    out = _core.mri_run(vol, float(frac), float(g), c, bool(skip_extraction), m, bias, int(classes), float(beta),
                        int(iterations), int(threads), progress, log, name)
    files = dict(out["volumes"])
    pve = {k[len("pve_"):-len(".nii.gz")]: v for k, v in files.items() if k.startswith("pve_")}
    return MriResult(mask=files["brain_mask.nii.gz"], brain=files["brain.nii.gz"], seg=files["seg.nii.gz"], pve=pve,
                     biascorr=files["biascorr.nii.gz"], layers=files["layers.nii.gz"],
                     info=json.loads(out["layers_json"]), times=list(out["times"]), files=files)


def evaluate(mask, truth, threshold: float = 0.5) -> dict:
    """Scores a mask against a reference on the same grid (voxels above ``threshold`` count):
    {"dice", "p95_mm" (95th-percentile symmetric surface distance), "mean_mm", "max_mm"}."""
    return dict(_core.mri_evaluate(_volume(mask, "mask"), _volume(truth, "truth"), float(threshold)))
