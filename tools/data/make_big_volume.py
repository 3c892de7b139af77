#!/usr/bin/env python3
"""A synthetic 512^3 int16 CT-like volume (air, a soft-tissue cylinder, a bone shell, 0.5 mm
voxels) as NIfTI-1, for the memory and load-time figures at scale; pure Python, no numpy.

  tools/data/make_big_volume.py OUT.nii [N]      (N: voxels per axis, 512; OUT.nii.gz compresses)
"""
import array
import gzip
import math
import struct
import sys

out = sys.argv[1]
n = int(sys.argv[2]) if len(sys.argv) > 2 else 512


def header():
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, n, n, n, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 4, 16)  # int16, 16 bits
    struct.pack_into("<8f", h, 76, 1, 0.5, 0.5, 0.5, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352.0)
    h[344:348] = b"n+1\0"
    return bytes(h)


def slice_bytes(z):
    # Radii change slowly with z: 16 distinct slices keep generation fast.
    band = z * 16 // n
    outer = n * (0.40 + 0.004 * band)
    inner = outer - n * 0.03
    row_cache = {}
    rows = []
    c = (n - 1) / 2
    for y in range(n):
        dy = y - c
        values = array.array("h", [-1000]) * n
        for x in range(n):
            r = math.hypot(x - c, dy)
            if r < inner:
                values[x] = 40
            elif r < outer:
                values[x] = 1200
        rows.append(values.tobytes())
    return b"".join(rows)


opener = gzip.open if out.endswith(".gz") else open
kwargs = {"compresslevel": 1} if out.endswith(".gz") else {}
cache = {}
with opener(out, "wb", **kwargs) as f:
    f.write(header())
    for z in range(n):
        band = z * 16 // n
        if band not in cache:
            cache[band] = slice_bytes(z)
        f.write(cache[band])
