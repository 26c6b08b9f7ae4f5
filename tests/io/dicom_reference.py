#!/usr/bin/python3
"""Reference values for the DICOM tests, from pydicom (an independent reader).

  dicom_reference.py datadir
      prints pydicom's test-file folder (exit 3 when pydicom or numpy is missing)
  dicom_reference.py reference OUTDIR FILE...
      for each FILE writes OUTDIR/<name>.f32 (float32, little endian: the frames of stack 0
      sorted along the slice normal, rows, columns; values pixel_array * RescaleSlope +
      RescaleIntercept, per frame for enhanced objects, times DoseGridScaling for RT Dose) and
      OUTDIR/manifest.json (dims, geometry in LPS mm, or why pydicom could not decode it)
  dicom_reference.py phantoms OUTDIR
      writes enhanced multi-frame phantoms (see write_phantoms) into OUTDIR

Geometry here is computed from the standard's fields by this script, not by LayerLens, so the
C++ test compares two independent readings.
"""
import json
import os
import sys
import warnings

try:
    import numpy as np
    import pydicom
    from pydicom.dataset import Dataset, FileMetaDataset
    from pydicom.sequence import Sequence
    from pydicom.uid import ExplicitVRLittleEndian, generate_uid
except ImportError as e:  # the C++ test skips with this message
    print("pydicom/numpy missing: %s" % e, file=sys.stderr)
    sys.exit(3)

warnings.simplefilter("ignore")


def macro(ds, f, name):
    """Functional-group macro `name` for frame f: per-frame item first, then shared."""
    groups = [ds.PerFrameFunctionalGroupsSequence[f]]
    if "SharedFunctionalGroupsSequence" in ds and len(ds.SharedFunctionalGroupsSequence):
        groups.append(ds.SharedFunctionalGroupsSequence[0])
    for g in groups:
        if name in g and len(g[name].value):
            return g[name].value[0]
    return None


def frame_table(ds):
    """Per frame: (ipp or None, row, col, dx, dy, slope, intercept, stack key)."""
    n = int(ds.get("NumberOfFrames", 1) or 1)
    rows = []
    if "PerFrameFunctionalGroupsSequence" in ds:
        for f in range(n):
            pos = macro(ds, f, "PlanePositionSequence")
            ori = macro(ds, f, "PlaneOrientationSequence")
            meas = macro(ds, f, "PixelMeasuresSequence")
            pvt = macro(ds, f, "PixelValueTransformationSequence")
            fc = macro(ds, f, "FrameContentSequence")
            iop = [float(v) for v in ori.ImageOrientationPatient]
            ps = [float(v) for v in meas.PixelSpacing] if meas is not None and "PixelSpacing" in meas else [1.0, 1.0]
            slope = float(pvt.RescaleSlope) if pvt is not None and "RescaleSlope" in pvt else 1.0
            icpt = float(pvt.RescaleIntercept) if pvt is not None and "RescaleIntercept" in pvt else 0.0
            key = f
            if fc is not None and "TemporalPositionIndex" in fc:
                key = int(fc.TemporalPositionIndex) * 1e9 + f
            rows.append(([float(v) for v in pos.ImagePositionPatient], iop[:3], iop[3:], ps[1], ps[0], slope, icpt, key))
        return rows
    ipp = [float(v) for v in ds.ImagePositionPatient] if "ImagePositionPatient" in ds else None
    iop = [float(v) for v in ds.ImageOrientationPatient] if "ImageOrientationPatient" in ds else [1, 0, 0, 0, 1, 0]
    ps = [float(v) for v in ds.PixelSpacing] if "PixelSpacing" in ds else [1.0, 1.0]
    slope = float(ds.RescaleSlope) if "RescaleSlope" in ds else 1.0
    icpt = float(ds.RescaleIntercept) if "RescaleIntercept" in ds else 0.0
    if "DoseGridScaling" in ds and "RescaleSlope" not in ds:
        slope = float(ds.DoseGridScaling)
    normal = np.cross(iop[:3], iop[3:])
    for f in range(n):
        p = ipp
        if ipp is not None and n > 1 and "GridFrameOffsetVector" in ds:
            off = [float(v) for v in ds.GridFrameOffsetVector]
            d = off[f] if off[0] == 0 else off[f] - ipp[2]
            p = list(np.asarray(ipp) + normal * d)
        rows.append((p, iop[:3], iop[3:], ps[1], ps[0], slope, icpt, f))
    return rows


def reference(outdir, files):
    os.makedirs(outdir, exist_ok=True)
    entries = []
    for path in files:
        name = os.path.basename(path)
        e = {"name": name}
        try:
            ds = pydicom.dcmread(path)
            arr = ds.pixel_array
        except Exception as ex:  # pydicom cannot decode it here (no handler, broken file, ...)
            e.update(status="skip", reason=("%s: %s" % (type(ex).__name__, ex)).splitlines()[0][:200])
            entries.append(e)
            continue
        try:
            table = frame_table(ds)
        except (AttributeError, KeyError, ValueError) as ex:
            e.update(status="skip", reason="no geometry for every frame: %s" % ex)
            entries.append(e)
            continue
        n = len(table)
        if n == 1 and arr.ndim == 2:
            arr = arr[np.newaxis]
        real = arr.astype(np.float64)
        for f, t in enumerate(table):
            real[f] = real[f] * t[5] + t[6]
        order = list(range(n))
        stacks = 1
        if table[0][0] is not None:
            normal = np.cross(table[0][1], table[0][2])
            pos = [float(np.dot(t[0], normal)) for t in table]
            order.sort(key=lambda f: (pos[f], table[f][7]))
            # Frames within 0.01 mm share a position: keep the first of each (stack 0).
            kept, last = [], None
            for f in order:
                if last is None or pos[f] - last > 0.01:
                    kept.append(f)
                    last = pos[f]
            stacks = n // len(kept)
            order = kept
        vals = real[order].astype("<f4")
        vals.tofile(os.path.join(outdir, name + ".f32"))
        e.update(status="ok", frames=len(order), stacks=stacks, rows=int(arr.shape[1]), cols=int(arr.shape[2]),
                 values=name + ".f32")
        first = table[order[0]]
        if first[0] is not None:
            e.update(ipp=first[0], row=first[1], col=first[2], dx=first[3], dy=first[4])
            if len(order) > 1:
                normal = np.cross(first[1], first[2])
                gaps = np.diff([np.dot(table[f][0], normal) for f in order])
                e.update(dz=float(gaps.mean()), even=bool(gaps.max() - gaps.min() < 1e-3 * abs(gaps.mean()) + 1e-4))
        entries.append(e)
    with open(os.path.join(outdir, "manifest.json"), "w") as fh:
        json.dump({"pydicom": pydicom.__version__, "files": entries}, fh, indent=1)


def enhanced(sop_class, frames, rows, cols, fill_frame):
    """Writes an enhanced multi-frame object; fill_frame(item, f) adds the per-frame macros."""
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = sop_class
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta = meta
    ds.is_little_endian, ds.is_implicit_VR = True, False
    ds.SOPClassUID, ds.SOPInstanceUID = sop_class, meta.MediaStorageSOPInstanceUID
    ds.Modality = "MR" if sop_class.endswith(".4.1") else "CT"
    ds.StudyInstanceUID, ds.SeriesInstanceUID = generate_uid(), generate_uid()
    ds.SeriesDescription = "layerlens phantom"
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.Rows, ds.Columns, ds.NumberOfFrames = rows, cols, frames
    ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 1
    ds.PerFrameFunctionalGroupsSequence = Sequence()
    for f in range(frames):
        item = Dataset()
        fill_frame(item, f)
        ds.PerFrameFunctionalGroupsSequence.append(item)
    return ds


def write_phantoms(outdir):
    """enhanced_mr_4d.dcm: Enhanced MR, 12 columns x 8 rows, 5 slices x 2 temporal positions,
    oblique (rows along (cos 30, sin 30, 0)), PixelSpacing 0.9\\0.8, slices 2.5 mm apart, frames
    stored shuffled, per-frame rescale; the real value of voxel (i, j, slice k) of temporal
    position t is 1000 t + 100 k + 10 j + i.
    enhanced_ct_uneven.dcm: Enhanced CT, 6 x 4, axial, slices at z = 0, 2, 4, 7, 9, 11 mm (uneven),
    shared geometry macros; real value 10 z + i (HU).
    enhanced_ct_no_position.dcm: the CT without PlanePositionSequence in frame 2.
    enhanced_ct_empty_orientation.dcm: the CT with an empty shared PlaneOrientationSequence."""
    os.makedirs(outdir, exist_ok=True)
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    row, col = np.array([c, s, 0.0]), np.array([-s, c, 0.0])
    normal = np.cross(row, col)
    origin = np.array([-40.0, 12.5, 30.0])
    nx, ny, nk, nt = 12, 8, 5, 2
    order = [7, 2, 9, 0, 4, 1, 8, 3, 6, 5]  # file frame f holds (slice, time) = divmod(order[f], nt)
    slopes = [1.0, 0.5, 0.25]
    stored = np.zeros((nk * nt, ny, nx), np.int16)

    def mr_frame(item, f):
        k, t = divmod(order[f], nt)
        a, b = slopes[f % 3], -50.0 * (f % 4)
        jj, ii = np.mgrid[0:ny, 0:nx]
        real = 1000 * t + 100 * k + 10 * jj + ii
        stored[f] = np.round((real - b) / a).astype(np.int16)
        pos = Dataset()
        pos.ImagePositionPatient = [float(v) for v in origin + normal * 2.5 * k]
        item.PlanePositionSequence = Sequence([pos])
        pvt = Dataset()
        pvt.RescaleSlope, pvt.RescaleIntercept, pvt.RescaleType = a, b, "US"
        item.PixelValueTransformationSequence = Sequence([pvt])
        fc = Dataset()
        fc.TemporalPositionIndex = t + 1
        fc.InStackPositionNumber = k + 1
        item.FrameContentSequence = Sequence([fc])

    ds = enhanced("1.2.840.10008.5.1.4.1.1.4.1", nk * nt, ny, nx, mr_frame)
    shared = Dataset()
    ori = Dataset()
    ori.ImageOrientationPatient = [float(v) for v in list(row) + list(col)]
    meas = Dataset()
    meas.PixelSpacing, meas.SliceThickness = [0.9, 0.8], 2.5
    shared.PlaneOrientationSequence, shared.PixelMeasuresSequence = Sequence([ori]), Sequence([meas])
    ds.SharedFunctionalGroupsSequence = Sequence([shared])
    ds.PixelData = stored.tobytes()
    ds.save_as(os.path.join(outdir, "enhanced_mr_4d.dcm"), write_like_original=False)

    zs = [0.0, 2.0, 4.0, 7.0, 9.0, 11.0]
    cx, cy = 6, 4
    ct = np.zeros((len(zs), cy, cx), np.int16)

    def ct_frame(item, f, with_position=True):
        ct[f] = (10 * zs[f] + np.arange(cx))[np.newaxis, :].repeat(cy, 0) + 1024
        if with_position:
            pos = Dataset()
            pos.ImagePositionPatient = [-10.0, -20.0, zs[f]]
            item.PlanePositionSequence = Sequence([pos])

    for name, missing in (("enhanced_ct_uneven.dcm", None), ("enhanced_ct_no_position.dcm", 2),
                          ("enhanced_ct_empty_orientation.dcm", None)):
        ds = enhanced("1.2.840.10008.5.1.4.1.1.2.1", len(zs), cy, cx, lambda item, f: ct_frame(item, f, f != missing))
        shared = Dataset()
        ori = Dataset()
        ori.ImageOrientationPatient = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        meas = Dataset()
        meas.PixelSpacing, meas.SliceThickness = [0.5, 0.5], 2.0
        pvt = Dataset()
        pvt.RescaleSlope, pvt.RescaleIntercept, pvt.RescaleType = 1.0, -1024.0, "HU"
        shared.PlaneOrientationSequence, shared.PixelMeasuresSequence = Sequence([ori]), Sequence([meas])
        if "empty_orientation" in name:
            shared.PlaneOrientationSequence = Sequence()
        shared.PixelValueTransformationSequence = Sequence([pvt])
        ds.SharedFunctionalGroupsSequence = Sequence([shared])
        ds.PixelData = ct.tobytes()
        ds.save_as(os.path.join(outdir, name), write_like_original=False)


def main(argv):
    if len(argv) == 2 and argv[1] == "datadir":
        import pydicom.data
        print(os.path.join(os.path.dirname(pydicom.data.__file__), "test_files"))
        return 0
    if len(argv) >= 3 and argv[1] == "reference":
        reference(argv[2], argv[3:])
        return 0
    if len(argv) == 3 and argv[1] == "phantoms":
        write_phantoms(argv[2])
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
