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


def test_c_ordered_is_copied_once_or_refused():
    c = np.ascontiguousarray(phantom(np.int32))
    vol = ll.Volume.from_numpy(c, AFFINE)  # copy=None: copies
    assert not np.shares_memory(vol.array, c)
    assert np.array_equal(vol.array, c)
    with pytest.raises(ValueError, match="x-fastest"):
        ll.Volume.from_numpy(c, AFFINE, copy=False)
    with pytest.raises(ValueError, match="x-fastest"):
        ll.Volume.from_numpy(phantom()[::2], AFFINE, copy=False)  # strided
    forced = ll.Volume.from_numpy(phantom(), AFFINE, copy=True)
    assert np.array_equal(forced.array, phantom())


def test_big_endian_and_read_only_are_copied():
    be = phantom().astype(">i2", order="F")
    vol = ll.Volume.from_numpy(be, AFFINE)
    assert vol.dtype == np.int16 and vol.array[3, 2, 1] == 123
    ro = phantom()
    ro.flags.writeable = False
    vol = ll.Volume.from_numpy(ro, AFFINE)
    assert not np.shares_memory(vol.array, ro) and vol.array[1, 1, 1] == 111


@pytest.mark.parametrize("dtype", [np.float64, np.int8, np.int64, np.complex64, np.bool_])
def test_unsupported_dtype_is_a_type_error(dtype):
    with pytest.raises(TypeError, match="unsupported dtype"):
        ll.Volume.from_numpy(np.zeros((4, 4, 4), dtype=dtype, order="F"), AFFINE)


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


def test_write_read_round_trip(tmp_path):
    vol = ll.Volume.from_numpy(phantom(), AFFINE)
    for name in ("p.nii.gz", "p.nrrd"):
        ll.write(vol, tmp_path / name)
        back = ll.read(tmp_path / name)
        assert np.array_equal(back.array, vol.array), name
        assert np.allclose(back.affine, AFFINE, atol=1e-5), name


def test_read_errors(tmp_path):
    missing = tmp_path / "missing.nii.gz"
    with pytest.raises(ll.InputError) as e:
        ll.read(missing)
    assert str(missing) in e.value.file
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
