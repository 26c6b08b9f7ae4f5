"""layerlens.mri: the chain on a phantom, the CLI's mask on MNI152 2 mm, evaluate(), callbacks."""
import numpy as np
import pytest

import layerlens as ll

MNI_HEAD = "groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz"
MNI_MASK = "groundtruth/skullstrip/mni152_t1_2mm_brain_mask.nii.gz"


def brain_phantom(n=28):
    """A skull-stripped 'brain': WM core, GM shell, CSF rim (T1 intensities), noise."""
    i, j, k = np.indices((n, n, n)) - (n - 1) / 2
    r = np.sqrt(i * i + j * j + k * k)
    a = np.zeros((n, n, n), np.float32)
    a[r < 12] = 30.0
    a[r < 10] = 70.0
    a[r < 6] = 110.0
    rng = np.random.default_rng(1)
    a[r < 12] += rng.normal(0, 2.0, size=int((r < 12).sum())).astype(np.float32)
    return ll.Volume.from_numpy(np.asfortranarray(a), np.diag([2.0, 2.0, 2.0, 1.0]))


def test_phantom_chain_and_progress():
    stages = []
    res = ll.mri.run(brain_phantom(), skip_extraction=True, bias="none", iterations=3,
                     progress=lambda stage, f: stages.append((stage, f)))
    assert isinstance(res, ll.mri.MriResult)
    assert stages and all(0.0 <= f <= 1.0 for _, f in stages)
    assert any(s == "segmentation" for s, _ in stages)
    n = 28
    seg = res.seg.array
    assert res.mask.dtype == np.uint8 and res.mask.array.sum() == pytest.approx((4 / 3) * np.pi * 12 ** 3, rel=0.1)
    c = (n - 1) // 2
    assert seg[c, c, c] == 3 and seg[c + 8, c, c] == 2 and seg[c + 11, c, c] in (1, 2)
    assert set(np.unique(seg)) == {0, 1, 2, 3}
    assert set(res.pve) == {"csf", "gm", "wm"}
    layers = res.layers.array
    assert layers.dtype == np.uint16 and 3020 <= layers[c, c, c] <= 4095 and 1900 <= layers[c + 8, c, c] <= 3013
    assert res.info["tf_preset"] == "mri-layers"
    # The layered volume renders with its preset and label-aware sampling.
    img = ll.render(res.layers, tf="mri-layers", size=32, lenses=[ll.Lens(16, 16, 8, layer="wm")])
    assert img[16, 16, 3] == 255


def test_c_order_input_gives_the_fortran_results():
    f = brain_phantom()
    a = np.ascontiguousarray(f.array)
    a[:, :, :9] = 0  # not symmetric in i, j, k any more: an axis mix-up shows
    c = ll.Volume.from_numpy(a, f.affine)
    assert c.order == "C"
    opts = dict(skip_extraction=True, bias="none", iterations=3)
    rc = ll.mri.run(c, **opts)
    rf = ll.mri.run(ll.Volume.from_numpy(np.asfortranarray(a), f.affine), **opts)
    for name in ("mask", "seg", "layers"):
        got, want = getattr(rc, name), getattr(rf, name)
        assert got.shape == want.shape == a.shape, name
        assert np.array_equal(got.array, want.array) and np.array_equal(got.affine, want.affine), name
    assert rc.mask.array[:, :, :9].sum() == 0
    score = ll.mri.evaluate(rc.mask, ll.Volume.from_numpy(np.ascontiguousarray(rf.mask.array), f.affine))
    assert score["dice"] == 1.0


def test_callback_exception_stops_the_run():
    def stop(stage, f):
        raise RuntimeError("stop at " + stage)

    with pytest.raises(RuntimeError, match="stop at"):
        ll.mri.run(brain_phantom(), skip_extraction=True, bias="none", iterations=2, progress=stop)


def test_bad_input():
    with pytest.raises(ll.InputError):
        ll.mri.run(ll.Volume.from_numpy(np.zeros((8, 8, 8), np.float32, order="F")))
    with pytest.raises(ll.InputError) as e:
        ll.mri.run(brain_phantom(), frac=1.5)
    assert e.value.field == "frac"
    with pytest.raises(ll.InputError):
        ll.mri.evaluate(brain_phantom(28), brain_phantom(20))


def test_evaluate_analytic():
    a = np.zeros((20, 20, 20), np.uint8, order="F")
    b = a.copy(order="F")
    a[5:15, 5:15, 5:15] = 1
    b[5:15, 5:15, 6:16] = 1  # shifted one voxel along k
    s = ll.mri.evaluate(ll.Volume.from_numpy(a), ll.Volume.from_numpy(b))
    assert s["dice"] == pytest.approx(2 * 900 / 2000)
    assert s["max_mm"] == pytest.approx(1.0) and s["p95_mm"] <= 1.0
    same = ll.mri.evaluate(ll.Volume.from_numpy(a), ll.Volume.from_numpy(a))
    assert same["dice"] == 1.0 and same["max_mm"] == 0.0


def test_mni152_mask_equals_the_cli(data, cli, tmp_path):
    head = data(MNI_HEAD)
    truth = data(MNI_MASK)
    out = tmp_path / "mri"
    cli("mri", head, "-o", out, "--bias", "none", "--iterations", "1", "--no-qc")
    res = ll.mri.run(head, bias="none", iterations=1)
    want = ll.read(out / "brain_mask.nii.gz")
    assert np.array_equal(res.mask.array, want.array)
    assert np.array_equal(res.mask.affine, want.affine) or np.allclose(res.mask.affine, want.affine, atol=1e-5)
    score = ll.mri.evaluate(res.mask, truth)
    assert score["dice"] >= 0.9 and 0 <= score["p95_mm"] < 10
