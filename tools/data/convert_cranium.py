#!/usr/bin/env python3
"""Converts InVesalius' Cranium.inv3 (a gzip-compressed tar) to a VTK XML image (.vti).

The project's main.plist gives the layout: matrix.dat is raw little-endian int16 in
C order of shape (z, y, x), i.e. x varies fastest -- the order VTK's point data uses --
with spacing (x, y, z) in mm and values already in Hounsfield units. InVesalius keeps the
matrix as VTK's DICOM readers hand it over, its rows flipped: row j of a slice is DICOM
row ny - 1 - j. DICOM's rows run from anterior to posterior (+y in the patient frame, LPS),
so the rows are flipped back here and the volume takes the identity direction: the face is
anterior (-y), the top of the skull superior (+z), and the head is no longer mirrored (a
flip of one axis is a reflection). tests/io/volume/cranium_anatomy_test.cpp checks it
against the anatomy: the teeth (> 2000 HU) are anterior and inferior.

The .vti is written with raw appended data so no numpy is needed; VTK reads it like any
other image. Its first comment names the conversion (MARKER below), so that
tools/fetch_data.sh converts again a file an older conversion wrote.
"""
import plistlib
import sys
import tarfile

from vti_raw import write_vti

MARKER = "volray cranium conversion 2: rows in DICOM order, identity direction (LPS)"


def main(src: str, dst: str) -> int:
    with tarfile.open(src, "r:gz") as tar:
        members = {m.name.rsplit("/", 1)[-1]: m for m in tar.getmembers() if m.isfile()}
        if "main.plist" not in members or "matrix.dat" not in members:
            print(f"{src}: not an InVesalius project (no main.plist / matrix.dat)", file=sys.stderr)
            return 1
        plist = plistlib.loads(tar.extractfile(members["main.plist"]).read())
        matrix = plist["matrix"]
        if matrix["dtype"] != "int16":
            print(f"{src}: expected int16 voxels, found {matrix['dtype']}", file=sys.stderr)
            return 1
        nz, ny, nx = matrix["shape"]
        sx, sy, sz = plist["spacing"]
        voxels = tar.extractfile(members[matrix["filename"]]).read()
    expected = nx * ny * nz * 2
    if len(voxels) != expected:
        print(f"{src}: matrix.dat has {len(voxels)} bytes, expected {expected}", file=sys.stderr)
        return 1
    # Each slice's rows in reverse order: row j takes row ny - 1 - j.
    row = nx * 2
    flipped = bytearray(expected)
    for k in range(nz):
        base = k * ny * row
        for j in range(ny):
            src_at = base + (ny - 1 - j) * row
            flipped[base + j * row : base + (j + 1) * row] = voxels[src_at : src_at + row]
    voxels = bytes(flipped)

    tmp = dst + ".part"
    write_vti(tmp, MARKER, (nx, ny, nz), (sx, sy, sz), "Int16", "HU", voxels)
    import os

    os.replace(tmp, dst)  # never leave a half-written volume behind
    print(f"wrote {dst}: {nx} x {ny} x {nz}, spacing {sx:.7g} x {sy:.7g} x {sz:.7g} mm, "
          f"modality {plist.get('modality', '?')}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print("usage: convert_cranium.py Cranium.inv3 OUT.vti", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
