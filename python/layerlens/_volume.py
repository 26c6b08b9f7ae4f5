"""Volume <-> nibabel. Voxel (i, j, k) of a Volume is ``img.dataobj[i, j, k]`` and the affine is
nibabel's (voxel to RAS+ mm), so nothing is reordered or flipped; arrays are shared, not copied,
wherever their memory allows it (Fortran order, as nibabel reads files, or C order)."""
from __future__ import annotations

import numpy as np

from . import _layerlens as _core

# The stored types a Volume holds; others are converted as LayerLens' own readers convert them.
_WIDEN = {
    np.dtype(np.int8): np.int16,
    np.dtype(np.uint32): np.float32,
    np.dtype(np.int64): np.float32,
    np.dtype(np.uint64): np.float32,
    np.dtype(np.float16): np.float32,
    np.dtype(np.float64): np.float32,
    np.dtype(np.bool_): np.uint8,
}


def from_nibabel(img, frame: int = 0) -> _core.Volume:
    """A Volume from a nibabel image (Nifti1Image, Nifti2Image, MGHImage, ...).

    The stored (unscaled) voxels are taken with the header's slope and intercept, so an int16
    CT stays int16. The array is shared (zero-copy) when it is contiguous in Fortran order (what
    nibabel reads from files) or C order (an in-memory image over a C-ordered array), aligned,
    writeable and in native byte order; otherwise it is copied once (see Volume.from_numpy with
    copy=None). A 4-D image gives its ``frame``-th volume. uint8, int16, uint16, int32 and
    float32 are kept; int8 becomes int16, other types float32 (as LayerLens' readers do; a copy).
    """
    dataobj = img.dataobj
    slope, inter = 1.0, 0.0
    if hasattr(dataobj, "get_unscaled"):
        data = np.asanyarray(dataobj.get_unscaled())
        s, i = getattr(dataobj, "slope", 1.0), getattr(dataobj, "inter", 0.0)
        slope = 1.0 if s is None or not np.isfinite(s) or s == 0 else float(s)
        inter = 0.0 if i is None or not np.isfinite(i) else float(i)
    else:
        data = np.asanyarray(dataobj)
    data = np.asarray(data)
    if data.ndim == 4:
        if not 0 <= frame < data.shape[3]:
            raise IndexError(f"from_nibabel: frame {frame} outside 0..{data.shape[3] - 1}")
        data = data[..., frame]
    elif data.ndim > 4 or data.ndim < 3:
        while data.ndim > 3 and data.shape[-1] == 1:
            data = data[..., 0]
        if data.ndim == 2:
            data = data[..., None]
    widen = _WIDEN.get(data.dtype.newbyteorder("="))
    if widen is not None:
        data = data.astype(widen)  # keeps the memory order
    vol = _core.Volume.from_numpy(data, np.asarray(img.affine, dtype=np.float64), copy=None)
    if slope != 1.0 or inter != 0.0:
        vol.set_rescale(slope, inter)
    return vol


def to_nibabel(vol: _core.Volume):
    """A nibabel Nifti1Image of the Volume: its array is ``vol.array`` (shared, no copy; Fortran or
    C order as ``vol.order``) and its affine ``vol.affine``; a Volume with a slope or intercept
    gives its real values instead (float32, a copy)."""
    import nibabel as nib

    if vol.slope != 1.0 or vol.inter != 0.0:
        # nibabel applies a header's scaling only to data it reads from a file: hand it the real
        # values instead (float32, a copy), which is what get_fdata() gives after a save and load.
        img = nib.Nifti1Image(values(vol), vol.affine)
    else:
        img = nib.Nifti1Image(vol.array, vol.affine)
    img.set_qform(vol.affine, code=1)
    img.set_sform(vol.affine, code=1)
    return img


def values(vol: _core.Volume) -> np.ndarray:
    """The real values (slope * stored + inter) as a float32 array indexed [i, j, k] (a copy)."""
    return vol.array.astype(np.float32) * np.float32(vol.slope) + np.float32(vol.inter)


def _array(vol: _core.Volume, dtype=None, copy=None):
    a = vol.array
    return a if dtype is None else a.astype(dtype)


def install() -> None:
    _core.Volume.from_nibabel = staticmethod(from_nibabel)
    _core.Volume.to_nibabel = to_nibabel
    _core.Volume.values = values
    _core.Volume.__array__ = _array
