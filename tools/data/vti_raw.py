"""Writes a VTK XML image (.vti) with raw appended data, no numpy needed: the bundled
data's conversions (convert_cranium.py, convert_cranium_masks.py) use it. The first comment
names the conversion (`marker`), so tools/fetch_data.sh can tell an older one."""


def write_vti(path: str, marker: str, dims, spacing, vtk_type: str, name: str, voxels: bytes):
    """Writes `path` (the caller renames it into place): dims (nx, ny, nz), spacing in mm,
    identity direction, origin 0; `voxels` little-endian, x fastest."""
    nx, ny, nz = dims
    sx, sy, sz = spacing
    header = (
        '<?xml version="1.0"?>\n'
        f"<!-- {marker} -->\n"
        '<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
        f'  <ImageData WholeExtent="0 {nx - 1} 0 {ny - 1} 0 {nz - 1}" Origin="0 0 0" '
        f'Spacing="{sx!r} {sy!r} {sz!r}" Direction="1 0 0 0 1 0 0 0 1">\n'
        f'    <Piece Extent="0 {nx - 1} 0 {ny - 1} 0 {nz - 1}">\n'
        f'      <PointData Scalars="{name}">\n'
        f'        <DataArray type="{vtk_type}" Name="{name}" format="appended" offset="0"/>\n'
        "      </PointData>\n"
        "    </Piece>\n"
        "  </ImageData>\n"
        '  <AppendedData encoding="raw">\n   _'
    )
    with open(path, "wb") as out:
        out.write(header.encode("ascii"))
        out.write(len(voxels).to_bytes(8, "little"))
        out.write(voxels)
        out.write(b"\n  </AppendedData>\n</VTKFile>\n")
