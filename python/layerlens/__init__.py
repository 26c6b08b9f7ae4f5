"""LayerLens for Python: read head CT / brain MRI, render them with trapezoid transfer
functions and a virtual lens, and turn a T1 into a layered volume, over the same C++ library as
the `layerlens` command. numpy arrays in and out, no copies where none are needed.

    import layerlens as ll
    vol = ll.read("head_ct.nii.gz")
    img = ll.render(vol, tf="ct-head", view="left", lenses=[ll.Lens(256, 200, 80, layer="bone")])
    img.save("lens.png")           # or just `img` in Jupyter

See docs/python.md for the whole API.
"""
from . import _layerlens as _core
from ._errors import InputError, UnsupportedError
from . import _volume, _transfer

_volume.install()
_transfer.install()

from ._layerlens import Band, BandList, TransferFunction, Volume, read, write  # noqa: E402
from ._render import Image, Lens, Renderer, read_png, render  # noqa: E402
from ._transfer import list_presets  # noqa: E402
from . import gesture, mri  # noqa: E402

__version__ = _core.__version__


def from_numpy(array, affine=None, copy=False) -> Volume:
    """Volume.from_numpy(array, affine, copy)."""
    return Volume.from_numpy(array, affine, copy)


def from_nibabel(img, frame: int = 0) -> Volume:
    """Volume.from_nibabel(img, frame)."""
    return _volume.from_nibabel(img, frame)


__all__ = [
    "Band", "BandList", "Image", "InputError", "Lens", "Renderer", "TransferFunction", "UnsupportedError", "Volume",
    "from_nibabel", "from_numpy", "gesture", "list_presets", "mri", "read", "read_png", "render", "write",
]
