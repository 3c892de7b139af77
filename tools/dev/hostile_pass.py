#!/usr/bin/env python3
"""A hostile user's pass over every command: each probe is a command line a careful user
could type by mistake (or on purpose at a limit). For each it records the exit status, the
number of lines on stderr, whether any input file changed, and the first message line, and
flags what the robustness rules forbid: a crash (signal), a changed input, an error exit
with other than one message line, library text, an unreadable number.

usage: tools/dev/hostile_pass.py [build/volray] [--markdown OUT.md]
Needs data/cranium_ct.vti (tools/fetch_data.sh); works in a temporary folder.
"""
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIBRARY_TEXT = re.compile(r"json\.exception|filesystem error|terminate called|ERROR: In |"
                          r"Assertion|std::|basic_string|libpng|what\(\)|Segmentation")
BAD_NUMBER = re.compile(r"-9223372036854775808|\binf mm|(?<!\")\bnan\b(?!\")|0\.000000 ")


# (what it probes, arguments; {d} is the work folder)
PROBES = [
    # 1. outputs over inputs, in every command
    ("render -o over the volume", "render {d}/v.vti -o {d}/v.vti"),
    ("render -o over the scene", "render {d}/s.json -o {d}/s.json"),
    ("render -o over its TF (png name)", "render {d}/v.vti --tf {d}/t.json -o {d}/t.json"),
    ("render -o over a label table", "render {d}/v.vti --labels {d}/l.mha --label-table {d}/tbl.txt -o {d}/tbl.txt"),
    ("render -o over the overlay TF", "render {d}/v.vti --overlay {d}/v.vti --overlay-tf {d}/t2.json -o {d}/t2.json"),
    ("reference -o over the TF", "reference {d}/v.vti --size 8 --tf {d}/t.json -o {d}/t.json"),
    ("reference --error-image over -o", "reference {d}/v.vti --size 8 -o {d}/r.exr --error-image {d}/r.exr"),
    ("compare --error-image over input a", "compare {d}/a.png {d}/b.png --error-image {d}/a.png"),
    ("compare --error-image over input b", "compare {d}/a.png {d}/b.png --error-image {d}/b.png"),
    ("bench --csv over its TF", "bench {d}/v.vti --size 8 --tf {d}/t.json --sweep step=1v --csv {d}/t.json"),
    ("bench --markdown over the volume", "bench {d}/v.vti --size 8 --sweep step=1v --markdown {d}/v.vti"),
    ("bench --plot over an input image name", "bench {d}/v.vti --size 8 --sweep step=1v --plot {d}/a.png --csv {d}/a.png"),
    ("bench --csv over a label table", "bench {d}/v.vti --size 8 --labels {d}/l.mha --label-table {d}/tbl.txt --sweep step=1v --csv {d}/tbl.txt"),
    ("tf -o over its input", "tf {d}/t.json -o {d}/t.json"),
    ("slice -o over the volume", "slice {d}/v.vti --plane axial -o {d}/v.vti"),
    ("slice -o over the TF", "slice {d}/v.vti --plane axial --tf {d}/t.json -o {d}/t.json"),
    ("batch: a view's scene beside it over the manifest", "batch {d}/m.png.json"),
    ("batch -o over the scene's TF sidecar", "batch --scene {d}/s.json {d}/v.vti -o {d}/t.png"),
    ("batch --orbit over the volume name", "batch --scene {d}/s.json {d}/v.vti --orbit 2 -o {d}/v.vti"),
    # 2. estimates against the truth
    ("max-error isosurface", "render {d}/ct.vti --max-error 0.004 --blend isosurface --iso 400 --size 96 -o {d}/iso.exr"),
    ("max-error mip", "render {d}/ct.vti --max-error 0.004 --blend mip --size 96 -o {d}/mip.exr"),
    ("max-error below the floor", "render {d}/v.vti --max-error 1e-9 --size 16 -o {d}/floor.exr"),
    ("max-error 1", "render {d}/v.vti --max-error 1 --size 16 -o {d}/one.exr"),
    ("bench sweep max-error", "bench {d}/v.vti --size 16 --sweep max-error=0.05,0.001"),
    ("max-error with single scattering", "render {d}/v.vti --max-error 0.02 --model single-scattering --size 16 -o {d}/ss.exr"),
    ("max-error with pre-interpolative", "render {d}/v.vti --max-error 0.01 --classification pre --size 16 -o {d}/pre.exr"),
    # 3. stated limits: at, below, above
    ("size 1x1", "render {d}/v.vti --size 1x1 -o {d}/s1.png"),
    ("size 0x10", "render {d}/v.vti --size 0x10 -o {d}/s0.png"),
    ("size 16385x2", "render {d}/v.vti --size 16385x2 -o {d}/sbig.png"),
    ("size 16384x8193 (one row past 2^27)", "render {d}/v.vti --size 16384x8193 -o {d}/sbig.exr"),
    ("size -5", "render {d}/v.vti --size -5 -o {d}/sneg.png"),
    ("tf-table-size 1", "render {d}/v.vti --tf-table-size 1 --size 8 -o {d}/tt.png"),
    ("tf-table-size 2 (limit)", "render {d}/v.vti --tf-table-size 2 --size 8 -o {d}/tt.png"),
    ("tf-table-size 16385 (above the context)", "render {d}/v.vti --tf-table-size 16385 --size 8 -o {d}/tt.png"),
    ("tf-table-size 65537", "render {d}/v.vti --tf-table-size 65537 --size 8 -o {d}/tt.png"),
    ("preint-size 1", "render {d}/v.vti --classification preintegrated --preint-size 1 --size 8 -o {d}/pi.png"),
    ("preint-size 100000", "render {d}/v.vti --classification preintegrated --preint-size 100000 --size 8 -o {d}/pi.png"),
    ("repeat 0", "render {d}/v.vti --repeat 0 --size 8 -o {d}/r0.png"),
    ("repeat 100001", "render {d}/v.vti --repeat 100001 --size 8 -o {d}/r0.png"),
    ("step 0", "render {d}/v.vti --step 0 --size 8 -o {d}/st.png"),
    ("step 1e-300", "render {d}/v.vti --step 1e-300 --size 8 -o {d}/st.png"),
    ("step 1e300", "render {d}/v.vti --step 1e300 --size 8 -o {d}/st.png"),
    ("step 0v", "render {d}/v.vti --step 0v --size 8 -o {d}/st.png"),
    ("step -1v", "render {d}/v.vti --step -1v --size 8 -o {d}/st.png"),
    ("reference size 4097x4096", "reference {d}/v.vti --size 4097x4096 -o {d}/rb.exr"),
    ("reference tolerance 1e-8", "reference {d}/v.vti --size 8 --tolerance 1e-8 -o {d}/rt.exr"),
    ("reference threads 257", "reference {d}/v.vti --size 8 --threads 257 -o {d}/rt.exr"),
    ("bench sweep of 10001 points", "bench {d}/v.vti --size 8 --sweep step=" + ",".join(str(1 + i) for i in range(101)) + " --sweep azimuth=" + ",".join(str(i) for i in range(100))),
    ("slice montage 0", "slice {d}/v.vti --plane axial --montage 0 -o {d}/m0.png"),
    ("slice montage 100000", "slice {d}/v.vti --plane axial --montage 100000 -o {d}/m0.png"),
    ("slice size 1x1", "slice {d}/v.vti --plane axial --size 1x1 -o {d}/sl1.png"),
    ("batch fps 0", "batch --scene {d}/s.json {d}/v.vti --orbit 2 --fps 0 -o {d}/o.mp4"),
    ("batch fps 121", "batch --scene {d}/s.json {d}/v.vti --orbit 2 --fps 121 -o {d}/o.mp4"),
    ("batch orbit 0", "batch --scene {d}/s.json {d}/v.vti --orbit 0 -o {d}/o_{frame}.png"),
    ("frame 1000001", "render {d}/v.vti --frame 1000001 --size 8 -o {d}/f.png"),
    ("VOLRAY_MAX_VOLUME_MB=0", "ENV:VOLRAY_MAX_VOLUME_MB=0 render {d}/v.vti --size 8 -o {d}/mb.png"),
    ("VOLRAY_MAX_VOLUME_MB=abc", "ENV:VOLRAY_MAX_VOLUME_MB=abc render {d}/v.vti --size 8 -o {d}/mb.png"),
    # 4. numbers without physical meaning
    ("shininess -1 in a scene", "render {d}/s_shininess.json -o {d}/p4.png"),
    ("ambient -0.1 in a scene", "render {d}/s_ambient.json -o {d}/p4.png"),
    ("light intensity -1", "render {d}/v.vti --model single-scattering --light-intensity -1 --size 8 -o {d}/p4.png"),
    ("albedo 1.5", "render {d}/v.vti --model single-scattering --albedo 1.5 --size 8 -o {d}/p4.png"),
    ("phase-g 1", "render {d}/v.vti --model single-scattering --phase henyey-greenstein --phase-g 1 --size 8 -o {d}/p4.png"),
    ("termination 1", "render {d}/v.vti --termination 1 --size 8 -o {d}/p4.png"),
    ("termination -0.1", "render {d}/v.vti --termination -0.1 --size 8 -o {d}/p4.png"),
    ("background 2,0,0", "render {d}/v.vti --background 2,0,0 --size 8 -o {d}/p4.png"),
    ("background nan", "render {d}/v.vti --background nan,0,0 --size 8 -o {d}/p4.png"),
    ("azimuth inf", "render {d}/v.vti --azimuth inf --size 8 -o {d}/p4.png"),
    ("elevation 1e308", "render {d}/v.vti --elevation 1e308 --size 8 -o {d}/p4.png"),
    ("TF opacity 2 in a file", "render {d}/v.vti --tf {d}/t_opacity2.json --size 8 -o {d}/p4.png"),
    ("TF unit distance 0", "render {d}/v.vti --tf {d}/t_unit0.json --size 8 -o {d}/p4.png"),
    ("TF colour -1", "render {d}/v.vti --tf {d}/t_colour.json --size 8 -o {d}/p4.png"),
    ("clip plane normal 0", "render {d}/v.vti --clip-plane 0,0,0,0,0,0 --size 8 -o {d}/p4.png"),
    ("crop inverted", "render {d}/v.vti --crop=10,0,0,10,0,10 --size 8 -o {d}/p4.png"),
    ("label opacity -1", "render {d}/s_labelopacity.json -o {d}/p4.png"),
    ("volume opacity -1", "render {d}/s_volopacity.json -o {d}/p4.png"),
    ("compare error-scale -1", "compare {d}/a.png {d}/b.png --error-image {d}/e.png --error-scale -1"),
    ("slice window 0", "slice {d}/v.vti --plane axial --window 0 --level 0 -o {d}/w.png"),
    ("slice window -5", "slice {d}/v.vti --plane axial --window -5 --level 0 -o {d}/w.png"),
    ("slice position nan", "slice {d}/v.vti --plane axial --position nan -o {d}/w.png"),
    ("interaction scale 0 in a scene", "render {d}/s_interaction.json -o {d}/p4.png"),
    # 5. what a file declares
    ("vti inline base64 cut", "info {d}/cut_inline.vti"),
    ("vti appended cut", "info {d}/cut_appended.vti"),
    ("nifti cut to half", "info {d}/cut.nii"),
    ("nifti.gz cut", "info {d}/cut.nii.gz"),
    ("mha cut", "info {d}/cut.mha"),
    ("nrrd cut", "info {d}/cut.nrrd"),
    ("legacy vtk cut", "info {d}/cut.vtk"),
    ("mnc cut", "info {d}/cut.mnc"),
    ("png cut as compare input", "compare {d}/cut.png {d}/b.png"),
    ("exr cut as compare input", "compare {d}/cut.exr {d}/cut.exr"),
    ("an empty file as volume", "info {d}/empty.nii"),
    ("a folder without DICOM", "info {d}/emptydir"),
    ("FreeSurfer LUT with a short line", "render {d}/v.vti --labels {d}/l.mha --label-table {d}/bad_lut.txt --size 8 -o {d}/p5.png"),
    ("MRIcron .lut of 100 bytes", "render {d}/v.vti --labels {d}/l.mha --label-table {d}/bad.lut --size 8 -o {d}/p5.png"),
    ("ctbl with a colour 300", "render {d}/v.vti --labels {d}/l.mha --label-table {d}/bad.ctbl --size 8 -o {d}/p5.png"),
    ("ParaView preset without points", "render {d}/v.vti --tf {d}/t_nopoints.json --size 8 -o {d}/p5.png"),
    ("Slicer .vp with counts that lie", "render {d}/v.vti --tf {d}/bad.vp --size 8 -o {d}/p5.png"),
    ("manifest with jobs: {}", "batch {d}/m_bad.json"),
    # 6. messages
    ("unknown command", "rendr {d}/v.vti"),
    ("missing -o", "render {d}/v.vti"),
    ("a missing volume", "render {d}/nope.vti -o {d}/p6.png"),
    ("a volume that is a folder of PNGs", "info {d}"),
    ("unknown scene key", "render {d}/s_unknown.json -o {d}/p6.png"),
    ("scene that is not JSON", "render {d}/notjson.json -o {d}/p6.png"),
    ("scene with a number 1e400", "render {d}/s_1e400.json -o {d}/p6.png"),
    ("a name 5000 characters long", "info {d}/" + "x" * 5000 + ".vti"),
    ("a TF preset misspelt", "render {d}/v.vti --tf ct-bonee --size 8 -o {d}/p6.png"),
    ("blend misspelt", "render {d}/v.vti --blend mipp --size 8 -o {d}/p6.png"),
    ("iso without isosurface (warning)", "render {d}/v.vti --iso 100 --size 8 -o {d}/p6.png"),
    ("isosurface without iso", "render {d}/v.vti --blend isosurface --size 8 -o {d}/p6.png"),
    ("crop leaving nothing (warning)", "render {d}/v.vti --crop=500,600,0,1,0,1 --size 8 -o {d}/p6.png"),
    ("iso outside the data (warning)", "render {d}/v.vti --blend isosurface --iso 1e6 --size 8 -o {d}/p6.png"),
    ("output in a missing folder", "render {d}/v.vti --size 8 -o {d}/no/such/dir/p.png"),
    ("output with an odd extension", "render {d}/v.vti --size 8 -o {d}/p.jpeg"),
    ("batch pattern with a wrong extension", "batch --scene {d}/s.json {d}/v.vti --orbit 36 -o {d}/o_{frame}.bmp"),
    ("info of a reference image", "info {d}/ref.exr"),
    ("compare of images of two sizes", "compare {d}/a.png {d}/small.png"),
    ("slice plane misspelt", "slice {d}/v.vti --plane axail -o {d}/p6.png"),
    ("tf of an unknown preset", "tf nonesuch -o {d}/t9.json"),
    ("render of a PNG as volume", "render {d}/a.png --size 8 -o {d}/p6.png"),
    ("series of a non-DICOM file", "info {d}/v.vti --series 1.2.3"),
    ("component 5 of a scalar volume", "render {d}/v.vti --component 5 --size 8 -o {d}/p6.png"),
    ("raw dims without type", "info {d}/raw.raw --raw-dims 4,4,4"),
    ("raw dims that do not fit the file", "info {d}/raw.raw --raw-dims 40,40,40 --raw-type u8"),
    # the viewer, without a display: what it reads is checked before the window
    ("view of a missing file", "ENV:DISPLAY= view {d}/nope.vti"),
    ("view --window 100x100", "ENV:DISPLAY= view {d}/v.vti --window 100x100"),
    ("view --layout misspelt", "ENV:DISPLAY= view {d}/v.vti --layout bogus"),
    ("view --max-error 2", "ENV:DISPLAY= view {d}/v.vti --max-error 2"),
    ("view without a display (after a warning)", "ENV:DISPLAY= view {d}/v.vti --iso 5"),
]


def digest(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        p = os.path.join(folder, name)
        if os.path.isfile(p):
            with open(p, "rb") as f:
                out[name] = hashlib.sha256(f.read()).hexdigest()
    return out


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)


def prepare(d, volray):
    ct = os.path.join(ROOT, "data", "cranium_ct.vti")
    shutil.copy(os.path.join(ROOT, "tests", "golden", "blob_phantom.vti"), f"{d}/v.vti")
    # a label map: 8^3 unsigned chars, label 1 in one half (MetaImage, written here)
    write(f"{d}/l.mha", b"ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementSpacing = 8 8 8\n"
          b"ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + bytes(256) + bytes([1]) * 256, "wb")
    if os.path.exists(ct):
        os.symlink(ct, f"{d}/ct.vti")
    run = lambda *a: subprocess.run([volray, *a], capture_output=True, check=True)
    run("tf", "ct-bone", "-o", f"{d}/t.json")
    run("tf", "hot", "-o", f"{d}/t2.json")
    run("render", f"{d}/v.vti", "--size", "16", "-o", f"{d}/a.png")
    run("render", f"{d}/v.vti", "--size", "16", "--azimuth", "30", "-o", f"{d}/b.png")
    run("render", f"{d}/v.vti", "--size", "8", "-o", f"{d}/small.png")
    run("reference", f"{d}/v.vti", "--size", "8", "-o", f"{d}/ref.exr")
    run("render", f"{d}/v.vti", "--size", "16", "-o", f"{d}/whole.exr")
    write(f"{d}/tbl.txt", "0 bg 0 0 0 0\n1 one 255 0 0 255\n")
    write(f"{d}/s.json", '{"volume": "v.vti", "transfer_function": "t.json", "render": {"width": 16, "height": 16}}')
    for name, render in [("shininess", '"shading": {"model": "blinn-phong", "shininess": -1}'),
                         ("ambient", '"shading": {"model": "blinn-phong", "ambient": -0.1}'),
                         ("interaction", '"interaction": {"scale": 0}'),
                         ("unknown", '"stepp": 1')]:
        write(f"{d}/s_{name}.json", '{"volume": "v.vti", "render": {"width": 8, "height": 8, %s}}' % render)
    write(f"{d}/s_1e400.json", '{"volume": "v.vti", "render": {"width": 1e400}}')
    write(f"{d}/s_labelopacity.json", '{"volumes": [{"volume": "v.vti"}, {"volume": "l.mha", "labels": {"opacity": -1}}], "render": {"width": 8, "height": 8}}')
    write(f"{d}/s_volopacity.json", '{"volumes": [{"volume": "v.vti"}, {"volume": "l.mha", "opacity": -1}], "render": {"width": 8, "height": 8}}')
    write(f"{d}/notjson.json", '{"volume": ')
    write(f"{d}/t_opacity2.json", '{"color": [[0, 1, 1, 1], [400, 1, 1, 1]], "opacity": [[0, 0], [400, 2]]}')
    write(f"{d}/t_unit0.json", '{"color": [[0, 1, 1, 1], [400, 1, 1, 1]], "opacity": [[0, 0], [400, 1]], "unit_distance": 0}')
    write(f"{d}/t_colour.json", '{"color": [[0, -1, 1, 1], [400, 1, 1, 1]], "opacity": [[0, 0], [400, 1]]}')
    write(f"{d}/t_nopoints.json", '[{"Name": "x", "ColorSpace": "RGB"}]')
    write(f"{d}/bad.vp", "1\n0\n0\n0\n0\n0\n0\n1\n0\n4 0 0 100 1\n0\n2 0 0 100 1\n0\n")
    write(f"{d}/bad_lut.txt", "0 bg 0 0 0 0\n1 one 255 0\n")
    write(f"{d}/bad.lut", "x" * 100)
    write(f"{d}/bad.ctbl", "0 bg 0 0 0 0\n1 one 300 0 0 255\n")
    write(f"{d}/m.png.json", '{"jobs": [{"scene": "s.json", "output": "m.png"}]}')
    write(f"{d}/m_bad.json", '{"jobs": {}}')
    write(f"{d}/empty.nii", "")
    os.mkdir(f"{d}/emptydir")
    write(f"{d}/raw.raw", "\0" * 64, "w")
    # cut files, written by volray's own readers' formats through VTK-free means: halves
    for src, dst in [("v.vti", "cut_appended.vti")]:
        data = open(f"{d}/{src}", "rb").read()
        write(f"{d}/{dst}", data[: len(data) // 2], "wb")
    inline = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian">'
              '<ImageData WholeExtent="0 3 0 3 0 3" Origin="0 0 0" Spacing="1 1 1"><Piece Extent="0 3 0 3 0 3">'
              '<PointData Scalars="v"><DataArray type="Float32" Name="v" format="binary">AAAAAAAAAAAAAAAA'
              '</DataArray></PointData></Piece></ImageData></VTKFile>\n')
    write(f"{d}/cut_inline.vti", inline)
    for ext in ["nii", "nii.gz", "mha", "nrrd", "vtk", "mnc", "png", "exr"]:
        made = f"{d}/whole_for_cut.{ext}"
        if ext in ("png", "exr"):
            made = f"{d}/a.png" if ext == "png" else f"{d}/whole.exr"
        elif ext == "mnc":
            write(f"{d}/cut.mnc", "CDF\x01" + "\0" * 60, "w")
            continue
        else:
            venv = os.path.join(ROOT, "build", "python-venv", "bin", "python")
            python = venv if os.path.exists(venv) else sys.executable
            conv = subprocess.run([python, "-c", CONVERT, f"{d}/v.vti", made],
                                  capture_output=True)
            if conv.returncode != 0:
                continue
        data = open(made, "rb").read()
        write(f"{d}/cut.{ext}", data[: len(data) * 2 // 3], "wb")


# Writes the phantom in another format with nibabel / plain headers (no VTK in Python).
CONVERT = r"""
import sys, struct, gzip, zlib, re, base64
src, dst = sys.argv[1], sys.argv[2]
text = open(src, 'rb').read()
# the phantom is an appended raw .vti: read its extent and float32 values the simple way
ext = [int(x) for x in re.search(rb'WholeExtent="([^"]+)"', text).group(1).split()]
dims = [ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1]
n = dims[0] * dims[1] * dims[2]
raw = bytes(4 * n)
if dst.endswith('.mha'):
    head = ('ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementType = MET_FLOAT\n'
            'ElementDataFile = LOCAL\n' % tuple(dims)).encode()
    open(dst, 'wb').write(head + raw)
elif dst.endswith('.nrrd'):
    head = ('NRRD0004\ntype: float\ndimension: 3\nsizes: %d %d %d\nencoding: raw\nendian: little\n\n'
            % tuple(dims)).encode()
    open(dst, 'wb').write(head + raw)
elif dst.endswith('.vtk'):
    head = ('# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS %d %d %d\n'
            'SPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA %d\nSCALARS v float 1\nLOOKUP_TABLE default\n'
            % (dims[0], dims[1], dims[2], n)).encode()
    open(dst, 'wb').write(head + raw)
elif dst.endswith('.nii') or dst.endswith('.nii.gz'):
    import nibabel, numpy
    img = nibabel.Nifti1Image(numpy.zeros(dims, numpy.float32), numpy.eye(4))
    nibabel.save(img, dst)
else:
    sys.exit(1)
"""


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    volray = os.path.abspath(args[0] if args else os.path.join(ROOT, "build", "volray"))
    markdown = sys.argv[sys.argv.index("--markdown") + 1] if "--markdown" in sys.argv else None
    rows, flagged = [], 0
    with tempfile.TemporaryDirectory(prefix="volray-hostile-") as d:
        prepare(d, volray)
        prepared = digest(d)
        for n, (what, line) in enumerate(PROBES, 1):
            env = dict(os.environ)
            if line.startswith("ENV:"):
                assignment, line = line[4:].split(" ", 1)
                key, value = assignment.split("=", 1)
                env[key] = value
            argv = [volray] + [a.replace("{d}", d) for a in line.split(" ")]
            try:
                r = subprocess.run(argv, capture_output=True, text=True, timeout=300, env=env,
                                   cwd=d)
                status, err = r.returncode, r.stderr
            except subprocess.TimeoutExpired:
                status, err = "timeout", ""
            after = digest(d)
            # the prepared inputs only: a probe's own output may replace an earlier probe's
            changed = [k for k in prepared if after.get(k) != prepared[k]]
            lines = [l for l in err.splitlines() if l.strip() and not l.startswith("reference [")]
            errors = [l for l in lines if not l.startswith("volray: warning")]
            problems = []
            if status == "timeout" or (isinstance(status, int) and status < 0):
                problems.append(f"crash/hang ({status})")
            if changed:
                problems.append("changed " + ",".join(changed))
            if status not in (0, "timeout") and len(errors) != 1:
                problems.append(f"{len(errors)} error lines")
            if LIBRARY_TEXT.search(err):
                problems.append("library text")
            if BAD_NUMBER.search(err):
                problems.append("unreadable number")
            first = (lines[0] if lines else (r.stdout.splitlines() or [""])[0] if status == 0 else "")
            first = first.replace(d, "D")[:150]
            flagged += bool(problems)
            rows.append((n, what, status, "; ".join(problems) or "ok", first))
            print(f"{n:3d} {status!s:>7} {'; '.join(problems) or 'ok':<24} {what}: {first}")
    print(f"\n{len(rows)} probes, {flagged} flagged")
    if markdown:
        with open(markdown, "w") as f:
            f.write("| # | probe | exit | verdict | first line |\n| --- | --- | --- | --- | --- |\n")
            for n, what, status, verdict, first in rows:
                f.write(f"| {n} | {what} | {status} | {verdict} | `{first.replace('|', '/')}` |\n")
    return 1 if flagged else 0


if __name__ == "__main__":
    sys.exit(main())
