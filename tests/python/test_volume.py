"""Volume: numpy in and out (zero-copy where the memory allows), nibabel, read/write, errors."""
import gc

import numpy as np
import pytest

import layerlens as ll

AFFINE = np.array([[-2.0, 0, 0, 90], [0, 3.0, 0, -120], [0, 0, 4.0, -70], [0, 0, 0, 1]])


def phantom(dtype=np.int16, shape=(8, 9, 10)):
    a = np.zeros(shape, dtype=dtype, order="F")
    i, j, k = np.indices(shape)
    a[...] = (i + 10 * j + 100 * k).astype(dtype)
    return a


def test_from_numpy_fortran_is_zero_copy_both_ways():
    a = phantom()
    vol = ll.Volume.from_numpy(a, AFFINE, copy=False)
    assert vol.shape == (8, 9, 10) and vol.dtype == np.int16
    assert np.shares_memory(vol.array, a)
    a[1, 2, 3] = 777  # writing through the caller's array is seen by the Volume ...
    assert vol.array[1, 2, 3] == 777
    vol.array[2, 3, 4] = -5  # ... and the other way round
    assert a[2, 3, 4] == -5
    assert vol.array.flags.f_contiguous and vol.array.flags.writeable
    # Voxel (i, j, k) is array[i, j, k]: the Volume's x-fastest index (k*ny + j)*nx + i.
    flat = np.frombuffer(vol.array.tobytes(order="A"), dtype=np.int16)
    assert flat[(4 * 9 + 3) * 8 + 2] == -5


def test_shared_array_outlives_its_name():
    a = phantom(np.float32)
    vol = ll.Volume.from_numpy(a, AFFINE)
    del a
    gc.collect()
    assert vol.array[7, 8, 9] == 7 + 80 + 900


def test_c_ordered_transpose_is_zero_copy():
    zyx = np.ascontiguousarray(phantom(np.uint16).transpose(2, 1, 0))  # C order, indexed [k, j, i]
    vol = ll.Volume.from_numpy(zyx.T, AFFINE, copy=False)
    assert np.shares_memory(vol.array, zyx)
    assert vol.array[3, 4, 5] == zyx[5, 4, 3] == 3 + 40 + 500


def test_from_numpy_c_order_is_zero_copy_both_ways():
    a = np.ascontiguousarray(phantom())  # C order, indexed [i, j, k] like nibabel's: k fastest
    vol = ll.Volume.from_numpy(a, AFFINE)
    assert vol.order == "C" and np.shares_memory(vol.array, a)
    assert vol.shape == a.shape == (8, 9, 10) and vol.array.flags.c_contiguous
    assert np.array_equal(vol.array, a) and vol.array[1, 2, 3] == 1 + 20 + 300
    a[1, 2, 3] = 777
    assert vol.array[1, 2, 3] == 777
    vol.array[2, 3, 4] = -5
    assert a[2, 3, 4] == -5
    # The user's geometry, although the Volume stores the axes in reverse.
    assert np.array_equal(vol.affine, AFFINE) and vol.spacing == (2.0, 3.0, 4.0)
    assert vol.orientation == "LAS" and "8x9x10 int16 (C order)" in repr(vol)
    assert vol.meta["numpy_order"] == "C"


def test_copy_changes_or_keeps_the_order():
    c = ll.Volume.from_numpy(np.ascontiguousarray(phantom(np.float32)), AFFINE)
    f = ll.Volume.from_numpy(phantom(np.float32), AFFINE)
    for vol in (c, f):
        for order, want in (("K", vol.order), ("F", "F"), ("C", "C")):
            k = vol.copy(order)
            assert k.order == want and not np.shares_memory(k.array, vol.array)
            assert np.array_equal(k.array, vol.array) and np.array_equal(k.affine, AFFINE)
            assert k.shape == vol.shape and k.spacing == vol.spacing
    with pytest.raises(ValueError, match="order"):
        c.copy("A")


def test_layouts_that_cannot_be_shared_are_refused_or_copied():
    strided = phantom()[::2]
    with pytest.raises(ValueError, match="not contiguous.*ascontiguousarray.*copy=True"):
        ll.Volume.from_numpy(strided, AFFINE)
    with pytest.raises(ValueError, match="not contiguous"):
        ll.Volume.from_numpy(np.ascontiguousarray(phantom()).transpose(1, 0, 2), AFFINE, copy=False)
    for copy in (True, None):  # True: always a copy; None: a copy where sharing is impossible
        vol = ll.Volume.from_numpy(strided, AFFINE, copy=copy)
        assert not np.shares_memory(vol.array, strided) and np.array_equal(vol.array, strided)
    for a in (phantom(), np.ascontiguousarray(phantom())):
        forced = ll.Volume.from_numpy(a, AFFINE, copy=True)
        assert not np.shares_memory(forced.array, a) and np.array_equal(forced.array, a)
        assert ll.Volume.from_numpy(a, AFFINE, copy=None).order == ("F" if a.flags.f_contiguous else "C")


def test_big_endian_and_read_only_are_refused_or_copied():
    be = phantom().astype(">i2", order="F")
    with pytest.raises(ValueError, match="byte order"):
        ll.Volume.from_numpy(be, AFFINE)
    vol = ll.Volume.from_numpy(be, AFFINE, copy=None)
    assert vol.dtype == np.int16 and vol.array[3, 2, 1] == 123
    ro = phantom()
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        ll.Volume.from_numpy(ro, AFFINE)
    vol = ll.Volume.from_numpy(ro, AFFINE, copy=True)
    assert not np.shares_memory(vol.array, ro) and vol.array[1, 1, 1] == 111


@pytest.mark.parametrize("dtype", [np.float64, np.int8, np.int64, np.complex64, np.bool_])
def test_unsupported_dtype_is_a_type_error(dtype):
    for order in "CF":
        with pytest.raises(TypeError, match="unsupported dtype.*uint8, int16, uint16, int32 or float32"):
            ll.Volume.from_numpy(np.zeros((4, 4, 4), dtype=dtype, order=order), AFFINE, copy=True)


def test_bad_shape_and_affine():
    with pytest.raises(ValueError, match="3-D"):
        ll.Volume.from_numpy(np.zeros((4, 4), np.float32), AFFINE)
    with pytest.raises(ValueError, match="4x4"):
        ll.Volume.from_numpy(phantom(), np.eye(3))
    with pytest.raises(ValueError, match="invertible"):
        ll.Volume.from_numpy(phantom(), np.diag([1.0, 0.0, 1.0, 1.0]))
    with pytest.raises(ll.InputError) as e:
        ll.Volume.from_numpy(np.zeros((0, 4, 4), np.float32, order="F"))
    assert e.value.field == "dims"
    with pytest.raises(TypeError):
        ll.Volume.from_numpy([[[1]]], AFFINE)


def test_geometry():
    vol = ll.Volume.from_numpy(phantom(), AFFINE)
    assert vol.spacing == (2.0, 3.0, 4.0)
    assert np.array_equal(vol.affine, AFFINE)
    assert vol.orientation == "LAS"
    assert ll.Volume.from_numpy(phantom()).spacing == (1.0, 1.0, 1.0)
    assert "8x9x10 int16" in repr(vol)
    assert vol.value_range() == (0.0, 7 + 80 + 900)


@pytest.mark.parametrize("order", ["F", "C"])
def test_write_read_round_trip(tmp_path, order):
    vol = ll.Volume.from_numpy(np.asarray(phantom(), order=order), AFFINE)
    assert vol.order == order
    for name in ("p.nii.gz", "p.nrrd"):
        ll.write(vol, tmp_path / name)
        back = ll.read(tmp_path / name)
        assert back.order == "F" and back.shape == vol.shape, name
        assert np.array_equal(back.array, vol.array), name
        assert np.allclose(back.affine, AFFINE, atol=1e-5), name


def test_c_order_written_file_reads_in_nibabel(nib, tmp_path):
    a = np.ascontiguousarray(phantom(np.float32))
    vol = ll.Volume.from_numpy(a, AFFINE)
    vol.set_rescale(2.0, -1.0)
    ll.write(vol, tmp_path / "c.nii.gz")
    img = nib.load(tmp_path / "c.nii.gz")
    assert img.shape == a.shape and np.array_equal(np.asanyarray(img.dataobj.get_unscaled()), a)
    assert np.allclose(img.affine, AFFINE, atol=1e-5)
    assert np.allclose(img.get_fdata(), a * 2.0 - 1.0)


def test_nibabel_round_trip_c_order(nib):
    a = np.ascontiguousarray(phantom(np.float32))
    img = nib.Nifti1Image(a, AFFINE)  # an in-memory image keeps the caller's C-ordered array
    vol = ll.Volume.from_nibabel(img)
    assert vol.order == "C" and np.shares_memory(vol.array, a) and np.array_equal(vol.affine, AFFINE)
    back = vol.to_nibabel()
    assert np.shares_memory(np.asanyarray(back.dataobj), a)
    assert np.array_equal(back.get_fdata(), a) and np.array_equal(back.affine, AFFINE)


def test_read_errors(tmp_path):
    missing = tmp_path / "missing.nii.gz"
    with pytest.raises(ll.InputError) as e:
        ll.read(missing)
    assert str(missing) in e.value.file and e.value.field == "path"
    bad = tmp_path / "broken.nii"
    bad.write_bytes(b"\x5c\x01\x00\x00" + b"\x00" * 100)
    with pytest.raises(ll.InputError) as e:
        ll.read(bad)
    assert "broken.nii" in e.value.file and isinstance(e.value, ValueError)
    with pytest.raises(ll.InputError) as e:
        ll.read(tmp_path, frame=-1)
    assert e.value.field == "frame"


def test_nibabel_round_trip_phantom(nib, tmp_path):
    vol = ll.Volume.from_numpy(phantom(np.float32), AFFINE)
    img = vol.to_nibabel()
    assert np.shares_memory(np.asanyarray(img.dataobj), vol.array)
    assert np.array_equal(img.affine, AFFINE) and np.array_equal(img.get_fdata(), vol.array)
    back = ll.Volume.from_nibabel(img)
    assert np.array_equal(back.array, vol.array) and np.array_equal(back.affine, vol.affine)
    nib.save(img, tmp_path / "x.nii.gz")  # what nibabel writes LayerLens reads
    r = ll.read(tmp_path / "x.nii.gz")
    assert np.array_equal(r.array, vol.array) and np.allclose(r.affine, AFFINE, atol=1e-5)
    scaled = ll.Volume.from_numpy(phantom(), AFFINE)
    scaled.set_rescale(2.0, -1.0)
    assert np.array_equal(scaled.to_nibabel().get_fdata(), phantom() * 2.0 - 1.0)


def test_nibabel_round_trip_ct(nib, data):
    path = data("ct/invesalius_cranium0051_head_ct_hu.nii.gz")
    img = nib.load(path)
    vol = ll.Volume.from_nibabel(img)
    assert vol.shape == img.shape and vol.dtype == img.get_data_dtype()
    assert np.array_equal(vol.array, np.asanyarray(img.dataobj))
    assert np.array_equal(vol.affine, img.affine)
    again = ll.Volume.from_nibabel(vol.to_nibabel())
    assert np.array_equal(again.array, vol.array) and np.array_equal(again.affine, img.affine)
    # The C++ reader agrees with nibabel: same voxels, same RAS+ affine.
    r = ll.read(path)
    assert np.array_equal(r.array, vol.array)
    assert np.allclose(r.affine, img.affine, atol=1e-4)
