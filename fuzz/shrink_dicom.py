#!/usr/bin/python3
"""Writes small fuzz seeds from real DICOM files: the pixel data cropped to the first 8 x 8
pixels of the first frame (Rows, Columns, NumberOfFrames updated), every other element and the
file's own transfer syntax kept. The header is what the DICOM path parses; 8 x 8 pixels keep the
frame reader and stacking in play while an input stays a few kB, so libFuzzer mutates headers
instead of pixels. Compressed (encapsulated) pixel data is copied as it is.
Usage: shrink_dicom.py OUT_FOLDER FILE..."""
import os
import sys

import pydicom

out = sys.argv[1]
for path in sys.argv[2:]:
    try:
        ds = pydicom.dcmread(path)
    except Exception as e:  # not DICOM, unreadable: no seed
        print(f"shrink_dicom: skipped {path}: {e}", file=sys.stderr)
        continue
    name = os.path.join(out, os.path.basename(os.path.dirname(path)) + "_" + os.path.basename(path))
    if "PixelData" in ds and not ds.file_meta.TransferSyntaxUID.is_compressed:
        rows, cols = int(ds.Rows), int(ds.Columns)
        bpp = int(ds.BitsAllocated) // 8 * int(ds.get("SamplesPerPixel", 1))
        r, c = min(rows, 8), min(cols, 8)
        px = ds.PixelData
        # Whole bytes per pixel only (1-bit data is left as it is); rows of the first frame.
        if bpp > 0 and len(px) >= rows * cols * bpp:
            ds.PixelData = b"".join(px[(y * cols) * bpp:(y * cols + c) * bpp] for y in range(r))
            ds.Rows, ds.Columns = r, c
            if "NumberOfFrames" in ds:
                ds.NumberOfFrames = 1
    ds.save_as(name, write_like_original=True)
