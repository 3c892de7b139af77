#!/usr/bin/env python3
"""Writes a seed corpus of small valid files for the volume reader fuzzer (first byte:
the extension index of volume_reader_fuzz.cpp)."""
import os, struct, sys, zlib

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
voxels = struct.pack("<8h", *range(8))
seeds = {
    1: b"# vtk DataFile Version 3.0\nseed\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
       b"ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS v short 1\nLOOKUP_TABLE default\n"
       + struct.pack(">8h", *range(8)),
    3: b"ObjectType = Image\nNDims = 3\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 0 0 0\n"
       b"ElementSpacing = 1 1 1\nDimSize = 2 2 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\n"
       + voxels,
    5: b"NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nspace: left-posterior-superior\n"
       b"space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\nencoding: raw\nendian: little\n\n"
       + voxels,
}
vti = (b'<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" '
       b'header_type="UInt64">\n<ImageData WholeExtent="0 1 0 1 0 1" Origin="0 0 0" Spacing="1 1 1">\n'
       b'<Piece Extent="0 1 0 1 0 1"><PointData Scalars="v"><DataArray type="Int16" Name="v" '
       b'format="appended" offset="0"/></PointData></Piece></ImageData>\n<AppendedData encoding="raw">\n_'
       + struct.pack("<Q", 16) + voxels + b"\n</AppendedData>\n</VTKFile>\n")
seeds[0] = vti
# NIfTI-1: a 348-byte header, 4 bytes of extension flags, then the voxels.
hdr = bytearray(348)
struct.pack_into("<i", hdr, 0, 348)
struct.pack_into("<8h", hdr, 40, 3, 2, 2, 2, 1, 1, 1, 1)
struct.pack_into("<hh", hdr, 70, 4, 16)  # datatype int16, bitpix
struct.pack_into("<8f", hdr, 76, 1, 1, 1, 1, 0, 0, 0, 0)
struct.pack_into("<f", hdr, 108, 352)
hdr[344:348] = b"n+1\0"
seeds[2] = bytes(hdr) + b"\0\0\0\0" + voxels
for index, content in seeds.items():
    with open(os.path.join(out, f"seed{index}"), "wb") as f:
        f.write(bytes([index]) + content)
print(f"wrote {len(seeds)} seeds to {out}")
