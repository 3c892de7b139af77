#!/usr/bin/env python3
"""A NaN-masked statistical map for the README's picture of masked data: three Gaussian
"activations" (peak t = 4 to 6, sigma 6 mm) inside the brain of the ch2 template, NaN
wherever the template is darker than 40 (outside the head's tissue), float32 NIfTI-1 with
the template's geometry. Pure Python (no numpy): ~20 s.

  tools/data/make_masked_map.py data/mri/ch2.nii.gz OUT.nii
"""
import array
import gzip
import math
import struct
import sys

src, out = sys.argv[1], sys.argv[2]
raw = gzip.open(src, "rb").read() if src.endswith(".gz") else open(src, "rb").read()
header = bytearray(raw[:348])
dims = struct.unpack_from("<8h", header, 40)
nx, ny, nz = dims[1], dims[2], dims[3]
datatype = struct.unpack_from("<h", header, 70)[0]
offset = int(struct.unpack_from("<f", header, 108)[0])
if datatype != 2:
    sys.exit(f"{src}: expected uint8 voxels (datatype 2), found {datatype}")
voxels = raw[offset:offset + nx * ny * nz]
nan = float("nan")
blobs = [((nx * 0.35, ny * 0.55, nz * 0.62), 6.0), ((nx * 0.66, ny * 0.45, nz * 0.55), 5.0),
         ((nx * 0.5, ny * 0.3, nz * 0.45), 4.0)]
two_sigma2 = 2 * 6.0 ** 2
values = array.array("f", bytes(4 * nx * ny * nz))
n = 0
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            if voxels[n] < 40:
                values[n] = nan
            else:
                t = 0.0
                for (cx, cy, cz), peak in blobs:
                    d2 = (i - cx) ** 2 + (j - cy) ** 2 + (k - cz) ** 2
                    if d2 < 400:
                        t += peak * math.exp(-d2 / two_sigma2)
                values[n] = t
            n += 1
struct.pack_into("<hh", header, 70, 16, 32)  # float32
struct.pack_into("<f", header, 108, 352.0)
struct.pack_into("<ff", header, 112, 1.0, 0.0)  # scl_slope, scl_inter
with open(out, "wb") as f:
    f.write(bytes(header) + b"\0" * 4)
    f.write(values.tobytes())
