"""Shared fixtures: the data folder, the CLI, and skips for what is missing."""
import os
import shutil
import subprocess
from pathlib import Path

import pytest

np = pytest.importorskip("numpy", reason="numpy is not installed (Debian: python3-numpy)")
ll = pytest.importorskip("layerlens", reason="the layerlens package is not built or not on PYTHONPATH")

CT = "ct/invesalius_cranium0051_head_ct_hu.nii.gz"
MNI_HEAD = "groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz"
MNI_MASK = "groundtruth/skullstrip/mni152_t1_2mm_brain_mask.nii.gz"


def data_root() -> Path:
    for var in ("LAYERLENS_DATA", "LAYERLENS_DEFAULT_DATA"):
        if os.environ.get(var):
            return Path(os.environ[var])
    return Path(__file__).resolve().parents[2].parent / "shared" / "data"


@pytest.fixture
def data():
    """data("ct/x.nii.gz") -> its path, or the test is skipped when the file is missing."""

    def get(rel: str) -> str:
        p = data_root() / rel
        if not p.exists():
            pytest.skip(f"missing test data: {p}")
        return str(p)

    return get


@pytest.fixture
def cli():
    """cli(*args) runs the build's `layerlens` and returns its stdout (skips without it)."""
    exe = None
    if os.environ.get("LAYERLENS_BIN_DIR"):
        exe = Path(os.environ["LAYERLENS_BIN_DIR"]) / "bin" / "layerlens"
    if exe is None or not exe.exists():
        found = shutil.which("layerlens")
        if not found:
            pytest.skip("the layerlens command is not built")
        exe = Path(found)

    def run(*args) -> str:
        r = subprocess.run([str(exe), "--quiet", *map(str, args)], capture_output=True, text=True)
        assert r.returncode == 0, f"layerlens {' '.join(map(str, args))}: {r.stderr}"
        return r.stdout

    return run


@pytest.fixture
def nib():
    return pytest.importorskip("nibabel", reason="nibabel is not installed (Debian: python3-nibabel)")
