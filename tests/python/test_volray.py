"""The Python module against the CLI and against itself: the same scene gives the CLI's
EXR; a nibabel image, a flipped array with its affine flipped to match, and a SimpleITK
image of the same data give the same picture; errors name what caused them; a loop does
not grow memory; a Renderer uploads its volume once. Run by ctest (label python) on the
module the one CMake build makes (build/python on PYTHONPATH)."""
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import volray

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PHANTOM = os.path.join(SOURCE, "tests", "golden", "blob_phantom.vti")
CT = os.path.join(SOURCE, "data", "cranium_ct.vti")
CLI = volray.cli_path()


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return r


def largest(a, b):
    return float(np.max(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64))))


def test_render_of_a_path_equals_the_cli_exr(tmp_path):
    exr = str(tmp_path / "cli.exr")
    cli("render", PHANTOM, "--tf", "ramp", "--size", "64x48", "--azimuth", "30",
        "--shading", "blinn-phong", "-o", exr)
    image = volray.render(PHANTOM, tf="ramp", size=(64, 48), azimuth=30, shading="blinn-phong")
    assert image.shape == (48, 64, 4) and image.dtype == np.float32
    assert largest(image, volray._volray.read_image(exr)) <= 1 / 255
    assert image.info["frame"]["render"]["width"] == 64


def blob(shape=(40, 36, 30)):
    """A smooth blob with a bright corner, so that a flip or a turn would show."""
    i, j, k = np.meshgrid(*[np.linspace(-1, 1, n) for n in shape], indexing="ij")
    return (100 * np.exp(-3 * (i ** 2 + j ** 2 + k ** 2)) + 60 * (i > 0.5) * (j > 0.3)).astype(
        np.float32)


AFFINE = np.array([[1.2, 0, 0, -20], [0, 0.9, 0, -15], [0, 0, 1.5, -22], [0, 0, 0, 1.0]])
VIEW = dict(tf="ramp", size=(56, 56), azimuth=35, elevation=20)


def test_nibabel_flipped_array_and_simpleitk_give_the_same_picture(tmp_path):
    nib = pytest.importorskip("nibabel")
    data = blob()
    path = str(tmp_path / "blob.nii.gz")
    nib.save(nib.Nifti1Image(data, AFFINE), path)
    from_path = volray.render(path, **VIEW)
    assert largest(volray.render(nib.load(path), **VIEW), from_path) <= 1 / 255
    # Flip i, and the affine with it: index i -> n - 1 - i lands on the same world points.
    n = data.shape[0]
    flip = np.array([[-1, 0, 0, n - 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    flipped = volray.render(data[::-1].copy(), affine=AFFINE @ flip, **VIEW)
    assert largest(flipped, from_path) <= 1 / 255
    # Not flipping the affine mirrors the picture: the test can fail.
    assert largest(volray.render(data[::-1].copy(), affine=AFFINE, **VIEW), from_path) > 0.05
    # SimpleITK holds [k, j, i] arrays and LPS geometry: RAS x and y negated.
    sitk = pytest.importorskip("SimpleITK")
    lps = np.diag([-1.0, -1.0, 1.0])
    spacing = np.linalg.norm(AFFINE[:3, :3], axis=0)
    image = sitk.GetImageFromArray(data.transpose(2, 1, 0))
    image.SetSpacing(spacing.tolist())
    image.SetOrigin((lps @ AFFINE[:3, 3]).tolist())
    image.SetDirection((lps @ (AFFINE[:3, :3] / spacing)).flatten().tolist())
    assert largest(volray.render(image, **VIEW), from_path) <= 1 / 255


def test_a_label_map_from_an_array_a_nibabel_image_and_a_file(tmp_path):
    nib = pytest.importorskip("nibabel")
    grid = volray.Volume.read(PHANTOM)
    i = np.arange(grid.dims[0])[:, None, None] + np.zeros(grid.dims)
    labels = np.where(i < grid.dims[0] // 2, 1, 2).astype(np.uint8)  # two halves
    # The phantom's LPS grid as a RAS affine (x and y negated), for the NIfTI file.
    affine = np.eye(4)
    affine[:3, :3] = np.diag([-1, -1, 1]) @ (grid.direction * np.array(grid.spacing))
    affine[:3, 3] = np.diag([-1, -1, 1]) @ np.array(grid.origin)
    path = str(tmp_path / "labels.nii.gz")
    nib.save(nib.Nifti1Image(labels, affine), path)
    exr = str(tmp_path / "cli.exr")
    view = dict(tf="ramp", size=(48, 40), label_mode="tint", azimuth=20)
    cli("render", PHANTOM, "--tf", "ramp", "--size", "48x40", "--labels", path, "--label-mode",
        "tint", "--azimuth", "20", "-o", exr)
    expected = volray._volray.read_image(exr)
    assert largest(volray.render(PHANTOM, labels=path, **view), expected) <= 1 / 255
    assert largest(volray.render(PHANTOM, labels=nib.load(path), **view), expected) <= 1 / 255
    in_memory = volray.Volume.from_array(labels, spacing=grid.spacing, origin=grid.origin,
                                         direction=grid.direction)
    assert largest(volray.render(PHANTOM, labels=in_memory, **view), expected) <= 1 / 255
    # The labels change the picture (the test can fail).
    assert largest(volray.render(PHANTOM, tf="ramp", size=(48, 40), azimuth=20), expected) > 0.05
    # A scene of several volumes, its second volume given as an array through layers=.
    scene = volray.Scene({"volumes": [{"volume": PHANTOM, "transfer_function": "ramp"},
                                      {"volume": "placeholder.nii", "labels": {"mode": "tint"}}],
                          "render": {"width": 48, "height": 40}, "camera": {"azimuth": 20}})
    assert largest(volray.render(scene=scene, layers=[in_memory]), expected) <= 1 / 255


def test_annotations_as_the_cli_draws_them(tmp_path):
    flags = ["--tf", "ramp", "--size", "160x120", "--color-bar", "--orientation-marker",
             "--label", "{name} {camera.azimuth}", "--azimuth", "25"]
    cli("render", PHANTOM, *flags, "-o", str(tmp_path / "cli.png"))
    image = volray.render(PHANTOM, tf="ramp", size=(160, 120), color_bar=True,
                          orientation_marker="cube", label="{name} {camera.azimuth}", azimuth=25)
    assert image.shape == (120, 160, 4) and image.figure.shape[0] > 120
    image.save(tmp_path / "py.png")
    image.save(tmp_path / "py.exr")
    read = volray._volray.read_image
    assert largest(read(str(tmp_path / "py.png")), read(str(tmp_path / "cli.png"))) == 0
    assert read(str(tmp_path / "py.exr")).shape == (120, 160, 4)  # EXR: the render alone


def test_an_array_with_spacing_origin_direction():
    data = blob()
    v = volray.Volume.from_array(data, spacing=(1, 2, 3), origin=(5, 6, 7))
    assert v.dims == data.shape and v.spacing == (1, 2, 3) and v.origin == (5, 6, 7)
    assert v.value_range[1] == pytest.approx(float(data.max()))
    with pytest.raises(volray.Error, match="not orthonormal|orthonormal"):
        volray.render(data, direction=[[1, 0, 0], [0, 2, 0], [0, 0, 1]], size=(8, 8))


def test_errors_name_what_caused_them():
    with pytest.raises(volray.Error, match="missing.vti"):
        volray.render("/nonexistent/missing.vti")
    with pytest.raises(volray.Error, match="keyword stepp: is not a scene setting"):
        volray.render(PHANTOM, stepp=1)
    with pytest.raises(volray.Error, match=r"keyword step \(/render/step\): must be positive"):
        volray.render(PHANTOM, step=-1)
    with pytest.raises(volray.Error, match="keyword blend"):
        volray.render(PHANTOM, blend="sideways")
    with pytest.raises(volray.Error, match="cannot render a dict"):
        volray.render({"not": "a volume"})
    with pytest.raises(volray.Error, match="complex128 is not a scalar field"):
        volray.render(np.ones((4, 4, 4), complex))
    with pytest.raises(volray.Error, match="no voxel is finite"):
        volray.render(np.full((4, 4, 4), np.nan))
    with pytest.raises(volray.Error, match="keyword size"):
        volray.render(PHANTOM, size=(0, 0))
    assert issubclass(volray.Error, Exception)


def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2 ** 20


def test_every_array_type_renders_as_its_float_values():
    data = blob()
    expected = volray.render(np.round(data).astype(np.float32), tf="ramp", size=(24, 24))
    for dtype in (np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.float64):
        image = volray.render(np.round(data).astype(dtype), tf="ramp", size=(24, 24))
        assert largest(image, expected) <= 1 / 255, dtype
    c_order = np.ascontiguousarray(np.round(data).astype(np.int16))
    assert largest(volray.render(c_order, tf="ramp", size=(24, 24)), expected) <= 1 / 255
    assert volray.render(data > 50, tf="ramp", size=(24, 24)).shape == (24, 24, 4)
    with pytest.raises(volray.Error, match="not a scalar field"):
        volray.render(data.astype(np.float16))
    # A wide integer range is held as floats, still exactly for these values.
    wide = np.round(data).astype(np.int32) * 1000
    assert volray.Volume.from_array(wide).value_range[1] == float(wide.max())


def test_a_hundred_renders_do_not_grow_memory():
    data = blob()
    for k in range(10):
        volray.render(data, tf="ramp", size=(64, 64), azimuth=k)
    before = rss_mb()
    for k in range(100):
        volray.render(data, tf="ramp", size=(64, 64), azimuth=k)
    grown = rss_mb() - before
    assert grown < 25, f"memory grew {grown:.1f} MB over 100 renders"


def test_a_float32_array_is_shared_not_copied():
    """A float32 array in Fortran order is the volume's voxels, not a copy of them: making
    a Volume of a 64 MB array adds almost nothing to the process (a float64 one, which is
    converted, adds its float32 copy, so the measure sees copies), the shared volume renders
    as a copy does, and it keeps the array alive. NaN voxels (masked) and whole numbers
    (16-bit codes) are copies; SimpleITK's array view is shared with the image kept alive."""
    import gc
    rng = np.random.default_rng(7)
    big = np.asfortranarray(rng.random((256, 256, 256), dtype=np.float32) * 100)
    before = rss_mb()
    shared = volray.Volume.from_array(big)
    grown = rss_mb() - before
    assert shared.shares_memory and grown < 8, f"sharing a 64 MB array grew {grown:.1f} MB"
    wide = big.astype(np.float64)
    before = rss_mb()
    copied = volray.Volume.from_array(wide)
    grown = rss_mb() - before
    assert not copied.shares_memory and grown > 48, f"a converted copy grew only {grown:.1f} MB"
    del shared, copied, wide, big
    data = np.asfortranarray(blob() + np.float32(0.25))
    a = volray.Volume.from_array(data)
    assert a.shares_memory
    expected = volray.render(data.astype(np.float64), **VIEW)
    assert largest(volray.render(a, **VIEW), expected) == 0
    del data
    gc.collect()
    assert largest(volray.render(a, **VIEW), expected) == 0  # the array lives on in a
    holed = np.asfortranarray(blob() + np.float32(0.25))
    holed[0, 0, 0] = np.nan
    assert not volray.Volume.from_array(holed).shares_memory
    assert not volray.Volume.from_array(np.asfortranarray(np.round(blob()))).shares_memory
    sitk = pytest.importorskip("SimpleITK")
    image = sitk.GetImageFromArray((blob() + np.float32(0.25)).transpose(2, 1, 0))
    v = volray.as_volume(image)
    assert v.shares_memory
    before = volray.render(v, **VIEW)
    del image
    gc.collect()
    assert largest(volray.render(v, **VIEW), before) == 0  # the image lives on in v


def test_a_renderer_uploads_its_volume_once_across_36_views(tmp_path):
    volume = CT if os.path.exists(CT) else PHANTOM
    renderer = volray.Renderer()
    start = time.perf_counter()
    times = [renderer.render(volume, size=(256, 256), azimuth=10 * k).info["frame_ms"]
             for k in range(36)]
    wall = time.perf_counter() - start
    assert renderer.uploads == 1
    # The figures, for the closing note; tools/bench/python_renderer.py compares with batch.
    print(f"36 views of {os.path.basename(volume)} at 256^2: median frame "
          f"{np.median(times):.1f} ms, {1000 * wall / 36:.1f} ms a view in Python")


def test_scene_load_edit_validate_save(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps({"volume": PHANTOM, "transfer_function": "ramp",
                                "render": {"width": 32, "height": 24}}))
    scene = volray.Scene.load(path)
    scene["camera"] = {"azimuth": 90}
    assert scene.validate()["camera"]["azimuth"] == 90
    saved = tmp_path / "saved.json"
    scene.save(saved)
    again = volray.render(scene=str(saved))
    assert again.shape == (24, 32, 4)
    assert largest(again, volray.render(PHANTOM, tf="ramp", size=(32, 24), azimuth=90)) == 0
    scene["render"] = {"step": 0}
    with pytest.raises(volray.Error, match="/render/step: must be positive"):
        scene.validate()
    with pytest.raises(volray.Error):
        scene.save(tmp_path / "refused.json")
    assert not (tmp_path / "refused.json").exists()


def test_reference_compare_and_max_error():
    gpu = volray.render(PHANTOM, tf="ramp", size=(24, 24), step=0.1)
    truth = volray.reference(PHANTOM, tf="ramp", size=(24, 24))
    metrics = volray.compare(gpu, truth)
    assert metrics["rmse"] < 0.01 and metrics["ssim"] > 0.95
    assert volray.compare(gpu, gpu)["rmse"] == 0
    chosen = volray.render(PHANTOM, tf="ramp", size=(48, 48), max_error=0.004)
    choice = chosen.info["max_error"]
    assert choice["met"] and choice["estimated_rmse"] <= 0.004 and choice["step_mm"] > 0


def test_notebook_display_and_orbit():
    image = volray.render(PHANTOM, tf="ramp", size=(16, 16))
    assert image._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    turn = volray.orbit(PHANTOM, frames=4, tf="ramp", size=(16, 16))
    assert len(turn) == 4 and largest(turn[0], turn[1]) > 0
    assert turn._repr_html_().count("data:image/png;base64,") == 4 + 1  # the first twice


def test_batch_and_the_command_line(tmp_path):
    (tmp_path / "scene.json").write_text(json.dumps(
        {"volume": PHANTOM, "transfer_function": "ramp", "render": {"width": 16, "height": 16}}))
    (tmp_path / "jobs.json").write_text(json.dumps(
        {"jobs": [{"scene": "scene.json", "orbit": {"frames": 3}, "output": "out/{frame}.png"}]}))
    summary = volray.batch(tmp_path / "jobs.json", progress=False)
    assert summary.startswith("3 done") and (tmp_path / "out" / "2.png").exists()
    (tmp_path / "bad.json").write_text(
        '{"jobs": [{"scene": "scene.json", "output": "x.png", "orbitt": 3}]}')
    with pytest.raises(volray.Error, match="orbitt: unknown field"):
        volray.batch(tmp_path / "bad.json", progress=False)
    r = subprocess.run([sys.executable, "-m", "volray", "--help"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0 and "render" in r.stdout


def test_renderers_side_by_side_keep_their_own_context():
    one, two = volray.Renderer(), volray.Renderer()
    a = one.render(PHANTOM, tf="ramp", size=(20, 20))
    two.render(blob(), tf="ramp", size=(20, 20))
    assert largest(one.render(PHANTOM, tf="ramp", size=(20, 20)), a) == 0
    del two
    assert largest(one.render(PHANTOM, tf="ramp", size=(20, 20)), a) == 0


def test_one_renderer_per_thread():
    results = {}

    def work(name):
        results[name] = volray.render(PHANTOM, tf="ramp", size=(16, 16))

    threads = [threading.Thread(target=work, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert largest(results["a"], results["b"]) == 0
