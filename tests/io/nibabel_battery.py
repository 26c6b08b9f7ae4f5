#!/usr/bin/python3
"""Writes a battery of NIfTI files with nibabel, and what nibabel reads back from each.

    nibabel_battery.py OUT_DIR              write the battery and OUT_DIR/manifest.json
    nibabel_battery.py --dump OUT_DIR FILE  describe files someone else wrote (same manifest form)

Each manifest case names a file, the frame to read, and nibabel's answer: `affine` (img.affine, or
the qform where LayerLens documents that it deviates), `dims` of the 3-D frame, and `values`, a file
of float64 little-endian values of img.get_fdata() for that frame, x fastest. `lossy` marks types a
Volume holds converted (float64 -> float32, uint32/int64/uint64 over int32 -> float32), where the
values agree to float32 precision only. `expect_error` names the InputError field instead.
Run by tests/io/test_nifti_battery.cpp with /usr/bin/python3 (Debian python3-nibabel).
"""
import json
import os
import sys

import nibabel as nib
import numpy as np

RNG = np.random.default_rng(15)
SHAPE = (7, 6, 5)


def issue_affine():
    # The file from issue 15: nibabel's default codes (qform 0, sform 2).
    a = np.diag([-0.38281247, 0.38281247, 0.25312501, 1.0])
    a[:3, 3] = [122.02, -122.02, -80.25]
    return a


def rotation(axis, deg):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    t = np.radians(deg)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * (k @ k)


def oblique_affine():
    a = np.eye(4)
    a[:3, :3] = rotation([0.3, -0.5, 0.8], 27) @ np.diag([0.9, 1.1, 2.3])
    a[:3, 3] = [-91.5, 12.25, 40.0]
    return a


def sheared_affine():
    a = oblique_affine()
    shear = np.array([[1, 0.2, -0.1], [0, 1, 0.35], [0, 0, 1]])
    a[:3, :3] = a[:3, :3] @ shear
    return a


def values(dtype, shape=SHAPE, big=False):
    dt = np.dtype(dtype)
    n = int(np.prod(shape))
    if dt.kind == 'f':
        v = RNG.normal(0, 1000, n)
    elif dt.kind in 'iu':
        info = np.iinfo(dt)
        lo, hi = int(info.min), int(info.max)
        if not big:  # values every Volume type up to int32 holds
            lo, hi = max(lo, -2**31), min(hi, 2**31 - 1)
        v = RNG.integers(lo, hi, n, dtype=np.int64 if hi < 2**63 else np.uint64, endpoint=True)
        v[:2] = [lo, hi]  # the extremes
    return v.astype(dt).reshape(shape, order='F')


class Battery:
    def __init__(self, out):
        self.out = out
        self.cases = []

    def path(self, fname):
        return os.path.join(self.out, fname)

    def save(self, name, img, fname, **kw):
        nib.save(img, self.path(fname))
        return self.record(name, fname, **kw)

    def record(self, name, fname, frame=0, lossy=False, affine_from='affine', note=None):
        img = nib.load(self.path(fname))
        data = np.asarray(img.get_fdata(), dtype=np.float64)
        frames = None
        if data.ndim >= 4:
            frames = data.shape[3]
            data = data[..., frame]
        while data.ndim < 3:
            data = data[..., np.newaxis]
        vfile = name + '.f64'
        data.astype('<f8').ravel(order='F').tofile(self.path(vfile))
        aff = img.affine if affine_from == 'affine' else img.header.get_qform()
        hdr = img.header
        case = dict(name=name, file=fname, frame=frame, frames=frames, dims=list(data.shape),
                    affine=np.asarray(aff, float).tolist(), values=vfile, lossy=lossy,
                    format='nifti2' if isinstance(hdr, nib.Nifti2Header) else 'nifti1',
                    qform_code=int(hdr['qform_code']), sform_code=int(hdr['sform_code']), note=note)
        self.cases.append(case)
        return case

    def error(self, name, img, fname, field, frame=0):
        nib.save(img, self.path(fname))
        self.cases.append(dict(name=name, file=fname, frame=frame, expect_error=field))

    def write(self):
        with open(self.path('manifest.json'), 'w') as f:
            json.dump(dict(nibabel=nib.__version__, cases=self.cases), f, indent=1)


def set_scl(path, slope, inter):
    """Writes scl_slope / scl_inter into an uncompressed .nii as given (nibabel's save recomputes them)."""
    with open(path, 'r+b') as f:
        hdr = nib.Nifti1Header.from_fileobj(f, check=False)
        hdr['scl_slope'] = slope
        hdr['scl_inter'] = inter
        f.seek(0)
        f.write(hdr.binaryblock)


def build(out):
    b = Battery(out)
    d16 = values(np.int16)

    # The issue's file, as nibabel saves it by default, plain and gzip'd.
    b.save('issue_nii', nib.Nifti1Image(values(np.int16, (20, 16, 12)), issue_affine()), 'issue.nii')
    b.save('issue_niigz', nib.Nifti1Image(values(np.float32, (20, 16, 12)), issue_affine()), 'issue.nii.gz')

    # Oblique and sheared (default codes: nibabel reads the sform).
    b.save('oblique', nib.Nifti1Image(d16, oblique_affine()), 'oblique.nii')
    b.save('sheared', nib.Nifti1Image(d16, sheared_affine()), 'sheared.nii.gz')
    b.save('sheared_nifti2', nib.Nifti2Image(d16, sheared_affine()), 'sheared2.nii.gz')

    # The 8 axis flips of each of the 6 axis permutations.
    base = np.diag([1.5, 2.0, 2.5])
    for p, perm in enumerate([(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]):
        for s in range(8):
            signs = [-1 if s & (1 << i) else 1 for i in range(3)]
            a = np.eye(4)
            a[:3, :3] = np.eye(3)[:, perm] @ np.diag(signs) @ base
            a[:3, 3] = [10.0 * signs[0], -20.0, 30.0 + p]
            b.save(f'axes_p{p}_s{s}', nib.Nifti1Image(d16, a), f'axes_p{p}_s{s}.nii')

    # sform only (scanner), qform only, both (different: the sform wins), neither (pixdim).
    img = nib.Nifti1Image(d16, oblique_affine())
    img.set_sform(oblique_affine(), code=1)
    img.set_qform(None, code=0)
    b.save('sform_only', img, 'sform_only.nii')
    img = nib.Nifti1Image(d16, np.eye(4))
    img.set_qform(oblique_affine(), code=1)
    img.set_sform(None, code=0)
    b.save('qform_only', img, 'qform_only.nii')
    img = nib.Nifti1Image(d16, np.eye(4))
    q = issue_affine()
    img.set_qform(q, code=1)
    img.set_sform(oblique_affine(), code=4)
    b.save('both_differ', img, 'both_differ.nii')
    img = nib.Nifti1Image(d16, issue_affine())
    img.set_sform(None, code=0)
    img.set_qform(None, code=0)
    b.save('neither', img, 'neither.nii')
    img = nib.Nifti2Image(d16, issue_affine())
    img.set_qform(oblique_affine(), code=2)
    img.set_sform(None, code=0)
    b.save('qform_only_nifti2', img, 'qform_only2.nii')
    # LayerLens' one documented deviation from nibabel: a sheared sform next to a valid qform
    # (dcm2niix's gantry-tilt output) reads through the qform.
    img = nib.Nifti1Image(d16, np.eye(4))
    img.set_sform(sheared_affine(), code=1)
    img.set_qform(sheared_affine(), code=1)  # nibabel stores the shear-free part
    b.save('sheared_sform_with_qform', img, 'sheared_with_qform.nii', affine_from='qform',
           note='deviation: sheared sform with qform_code > 0 reads through the qform')

    # NIfTI-2 and pairs.
    b.save('nifti2_nii', nib.Nifti2Image(d16, issue_affine()), 'n2.nii')
    b.save('nifti2_niigz', nib.Nifti2Image(values(np.float64), oblique_affine()), 'n2.nii.gz', lossy=True)
    b.save('nifti1_pair', nib.Nifti1Pair(d16, oblique_affine()), 'pair1.hdr')
    b.record('nifti1_pair_by_img', 'pair1.img')
    b.save('nifti1_pair_gz', nib.Nifti1Pair(values(np.uint8), issue_affine()), 'pair1gz.hdr.gz')
    b.record('nifti1_pair_gz_by_img', 'pair1gz.img.gz')
    b.save('nifti2_pair', nib.Nifti2Pair(values(np.int32), sheared_affine()), 'pair2.hdr')

    # Every scalar type of the standard.
    for dt, big, lossy in [(np.int8, False, False), (np.uint8, False, False), (np.int16, False, False),
                           (np.uint16, False, False), (np.int32, False, False), (np.uint32, False, False),
                           (np.uint32, True, True), (np.int64, False, False), (np.int64, True, True),
                           (np.uint64, False, False), (np.uint64, True, True), (np.float32, False, False),
                           (np.float64, False, True)]:
        name = f'dtype_{np.dtype(dt).name}' + ('_big_values' if big else '')
        img = nib.Nifti1Image(values(dt, big=big), oblique_affine(), dtype=dt)
        b.save(name, img, name + '.nii', lossy=lossy)
    f = values(np.float32)
    f.ravel(order='F')[:4] = [np.nan, np.inf, -np.inf, -0.0]
    b.save('float32_nan_inf', nib.Nifti1Image(f, np.eye(4)), 'nan_inf.nii')

    # scl_slope / scl_inter, including slope 0 and NaN (no scaling, the intercept is ignored).
    for name, dt, slope, inter in [('scl_int16_half', np.int16, 0.5, -100.0), ('scl_uint8_2_10', np.uint8, 2.0, 10.0),
                                   ('scl_slope0', np.int16, 0.0, 5.0), ('scl_slope_nan', np.int16, np.nan, 5.0),
                                   ('scl_float32', np.float32, 3.0, 1.0), ('scl_int32_baked', np.int32, 1.0, -1024.0),
                                   ('scl_uint16_ct', np.uint16, 1.0, -1024.0), ('scl_int8', np.int8, 0.25, 0.125),
                                   ('scl_float64', np.float64, -2.0, 7.5)]:
        fname = name + '.nii'
        nib.save(nib.Nifti1Image(values(dt), issue_affine(), dtype=dt), b.path(fname))
        set_scl(b.path(fname), slope, inter)
        b.record(name, fname, lossy=np.dtype(dt) == np.float64)

    # Big-endian files.
    for name, dt, cls, hcls in [('be_int16', np.int16, nib.Nifti1Image, nib.Nifti1Header),
                                ('be_float64', np.float64, nib.Nifti1Image, nib.Nifti1Header),
                                ('be_uint32', np.uint32, nib.Nifti1Image, nib.Nifti1Header),
                                ('be_nifti2_float32', np.float32, nib.Nifti2Image, nib.Nifti2Header)]:
        hdr = hcls(endianness='>')
        hdr.set_data_dtype(np.dtype(dt).newbyteorder('>'))
        img = cls(values(dt), oblique_affine(), header=hdr)
        case = b.save(name, img, name + '.nii.gz', lossy=np.dtype(dt) == np.float64)
        assert nib.load(b.path(case['file'])).header.endianness == '>'

    # 4-D: every frame reads on its own; nibabel's frame N is ours.
    d4 = values(np.int16, SHAPE + (4,))
    b.save('frames4_f0', nib.Nifti1Image(d4, issue_affine()), 'frames4.nii.gz', frame=0)
    for t in (1, 3):
        b.record(f'frames4_f{t}', 'frames4.nii.gz', frame=t)
    d4f = values(np.float32, SHAPE + (3,))
    b.save('frames3_float_nifti2_f2', nib.Nifti2Image(d4f, oblique_affine()), 'frames3.nii', frame=2)
    b.save('frames1', nib.Nifti1Image(values(np.uint8, SHAPE + (1,)), issue_affine()), 'frames1.nii')
    b.save('frames_be_pair_f1', nib.Nifti1Pair(values(np.int16, SHAPE + (2,)), issue_affine(),
                                               header=nib.Nifti1Header(endianness='>')), 'frames_be.hdr', frame=1)
    b.save('image2d', nib.Nifti1Image(values(np.int16, (9, 8)), issue_affine()), 'image2d.nii')

    # Refused, with the field named.
    b.cases.append(dict(name='frame_past_count', file='frames4.nii.gz', frame=4, expect_error='--frame'))
    b.cases.append(dict(name='frame_negative', file='frames4.nii.gz', frame=-1, expect_error='--frame'))
    b.error('dims5', nib.Nifti1Image(values(np.int16, (4, 3, 2, 1, 3)), np.eye(4)), 'dims5.nii', 'dim[5..7]')
    rgb = np.zeros(SHAPE, dtype=[('R', 'u1'), ('G', 'u1'), ('B', 'u1')])
    b.error('rgb24', nib.Nifti1Image(rgb, np.eye(4)), 'rgb24.nii', 'datatype')
    b.error('complex64', nib.Nifti1Image(np.zeros(SHAPE, np.complex64), np.eye(4)), 'complex64.nii', 'datatype')
    b.write()


def dump(out, files):
    b = Battery(out)
    for i, f in enumerate(files):
        b.out = os.path.dirname(os.path.abspath(f))
        case = b.record(f'dump{i}', os.path.basename(f))
        case['values'] = os.path.join(b.out, case['values'])
        case['file'] = os.path.abspath(f)
    b.out = out
    b.write()


if __name__ == '__main__':
    if len(sys.argv) >= 3 and sys.argv[1] == '--dump':
        dump(sys.argv[2], sys.argv[3:])
    elif len(sys.argv) == 2:
        os.makedirs(sys.argv[1], exist_ok=True)
        build(sys.argv[1])
    else:
        sys.exit(__doc__)
