#!/usr/bin/env python3
"""Converts the two masks of InVesalius' Cranium.inv3 into one label map beside the CT.

The project holds mask_0.dat and mask_1.dat (uint8, shape (z, y, x) = 109 x 257 x 257:
one more slice, row and column than the CT's matrix, index 0 of each axis a border
InVesalius keeps; 255 marks a voxel in the mask) and mask_N.plist with each mask's name,
colour, opacity and threshold range. The inner 108 x 256 x 256 voxels match the CT's and
are flipped the same way (tools/data/convert_cranium.py: rows back in DICOM order).

Written: a .vti (UInt8 labels on the CT's grid) where label 1 is mask 0 and label 2 is
mask 1 outside mask 0 (InVesalius' masks overlap: "Máscara 1" thresholds 226..3071 HU,
bone; "Máscara 2" -142..2986 HU, skin and everything in it), and an ITK-SNAP label
description (.txt) with the masks' names, colours and opacities.
"""
import os
import plistlib
import sys
import tarfile

from vti_raw import write_vti

MARKER = "volray cranium masks conversion 1: labels on the CT's grid, rows in DICOM order"


def main(src: str, dst_vti: str, dst_table: str) -> int:
    with tarfile.open(src, "r:gz") as tar:
        members = {m.name.rsplit("/", 1)[-1]: m for m in tar.getmembers() if m.isfile()}
        plist = plistlib.loads(tar.extractfile(members["main.plist"]).read())
        nz, ny, nx = plist["matrix"]["shape"]
        sx, sy, sz = plist["spacing"]
        masks = []
        for key in sorted(plist.get("masks", {}), key=int):
            info = plistlib.loads(tar.extractfile(members[plist["masks"][key]]).read())
            shape = info["mask_shape"]
            if shape != [nz + 1, ny + 1, nx + 1]:
                print(f"{src}: mask {key} has shape {shape}, expected {[nz + 1, ny + 1, nx + 1]}",
                      file=sys.stderr)
                return 1
            data = tar.extractfile(members[info["mask_file"]]).read()
            if len(data) != (nz + 1) * (ny + 1) * (nx + 1):
                print(f"{src}: {info['mask_file']} has {len(data)} bytes", file=sys.stderr)
                return 1
            masks.append((info, data))
    if len(masks) != 2:
        print(f"{src}: expected two masks, found {len(masks)}", file=sys.stderr)
        return 1
    labels = bytearray(nx * ny * nz)
    counts = [0, 0, 0]
    for k in range(nz):
        for j in range(ny):
            src_row = ny - 1 - j  # rows back in DICOM order, as the CT's
            at = ((k + 1) * (ny + 1) + (src_row + 1)) * (nx + 1) + 1
            out = (k * ny + j) * nx
            bone = masks[0][1][at : at + nx]
            skin = masks[1][1][at : at + nx]
            for i in range(nx):
                v = 1 if bone[i] >= 128 else 2 if skin[i] >= 128 else 0
                labels[out + i] = v
                counts[v] += 1
    tmp = dst_vti + ".part"
    write_vti(tmp, MARKER, (nx, ny, nz), (sx, sy, sz), "UInt8", "labels", bytes(labels))
    lines = ["# ITK-SnAP Label Description File",
             f"# {MARKER}",
             "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL",
             '    0     0    0    0     0    0  0    "Clear Label"']
    for n, (info, _) in enumerate(masks, start=1):
        r, g, b = (round(255 * c) for c in info["colour"])
        lo, hi = info["threshold_range"]
        name = f"{info['name']} ({lo}..{hi} HU)"
        lines.append(f'{n:5d} {r:5d} {g:4d} {b:4d} {info["opacity"]:5.2f}    1  1    "{name}"')
    tmp_table = dst_table + ".part"
    with open(tmp_table, "w", encoding="utf-8") as out:
        out.write("\n".join(lines) + "\n")
    os.replace(tmp, dst_vti)
    os.replace(tmp_table, dst_table)
    print(f"wrote {dst_vti} ({counts[1]} voxels label 1, {counts[2]} label 2) and {dst_table}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print("usage: convert_cranium_masks.py Cranium.inv3 OUT.vti OUT.txt", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3]))
