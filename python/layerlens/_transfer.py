"""Presets and the default transfer function of a volume."""
from __future__ import annotations

import os
from pathlib import Path

from . import _layerlens as _core
from ._errors import InputError

_PACKAGE_PRESETS = Path(__file__).resolve().parent / "presets"

# The C++ library (the input resolver's default TF, TF files naming a preset) looks for presets
# beside the running executable, which here is python: give it the package's folder too, after
# the user's own ($LAYERLENS_PRESETS keeps its order and comes first).
if _PACKAGE_PRESETS.is_dir():
    _user = os.environ.get("LAYERLENS_PRESETS", "")
    if str(_PACKAGE_PRESETS) not in _user.split(os.pathsep):
        os.environ["LAYERLENS_PRESETS"] = os.pathsep.join(p for p in (_user, str(_PACKAGE_PRESETS)) if p)


def preset_dirs() -> list:
    """Folders searched for presets, in order: $LAYERLENS_PRESETS, the C++ library's own
    (<exe>/../share/layerlens/presets), then the presets shipped in this package."""
    dirs = [Path(d) for d in _core.preset_search_path()]
    if _PACKAGE_PRESETS.is_dir():
        dirs.append(_PACKAGE_PRESETS)
    return dirs


def list_presets() -> list:
    """Names of the presets found (first folder wins for a repeated name), sorted."""
    names = set()
    for d in preset_dirs():
        names.update(p.stem for p in d.glob("*.json"))
    return sorted(names)


def preset(name: str) -> _core.TransferFunction:
    """A named preset ("ct-head", "mri-t1", "mri-layers", ...)."""
    if not name or os.sep in name or name.endswith(".json"):
        raise InputError(f"{name}: preset: expected a preset name (TransferFunction.load reads files)", name, "preset")
    for d in preset_dirs():
        p = d / (name + ".json")
        if p.is_file():
            tf = _core.TransferFunction.load(str(p))
            if not tf.name:
                tf.name = name
            return tf
    raise InputError(f"{name}: preset: no such preset (presets: {', '.join(list_presets()) or 'none found'}; "
                     "set LAYERLENS_PRESETS to add folders)", name, "preset")


def default_for(volume: _core.Volume) -> _core.TransferFunction:
    """The TF render() uses when none is given, chosen by the C++ input resolver exactly as
    `layerlens render` chooses it without --tf (ct-head for a CT, the automatic TF from the
    histogram for a volume it cannot name), in data units."""
    return _core.default_tf(volume)


def as_tf(tf, volume: _core.Volume) -> _core.TransferFunction:
    """tf as a TransferFunction: None (the default for the volume), a preset name, a JSON path,
    or a TransferFunction."""
    if tf is None:
        return default_for(volume)
    if isinstance(tf, _core.TransferFunction):
        return tf
    if isinstance(tf, os.PathLike) or (isinstance(tf, str) and (os.sep in tf or tf.endswith((".json", ".txt")))):
        return _core.TransferFunction.load(os.fspath(tf))
    if isinstance(tf, str):
        return preset(tf)
    raise TypeError(f"tf: expected a TransferFunction, a preset name, a file path or None, got {type(tf).__name__}")


def install() -> None:
    _core.TransferFunction.preset = staticmethod(preset)
    _core.TransferFunction.default_for = staticmethod(default_for)
    _core.TransferFunction.list_presets = staticmethod(list_presets)
