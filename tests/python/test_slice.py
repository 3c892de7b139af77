"""`volray slice` (CONTRACT §15) against a numpy reslice written from the contract alone:
the pixel grid from the volume's box in the patient frame (LPS), each pixel's world point
through nibabel's affine into voxel indices, trilinear there. For an axis-aligned and an
oblique NIfTI and each plane, to 1/255; and the orientation: the patient's left on the
image's right (radiological) or left (neurological)."""
import json
import os
import subprocess

import numpy as np
import pytest

import volray

CLI = volray.cli_path()
LPS = np.diag([-1.0, -1.0, 1.0])  # RAS -> LPS

# The contract's table: (right, down, normal) in LPS for each plane, radiological.
FRAMES = {
    "axial": ([1, 0, 0], [0, 1, 0], [0, 0, 1]),
    "coronal": ([1, 0, 0], [0, 0, -1], [0, 1, 0]),
    "sagittal": ([0, 1, 0], [0, 0, -1], [1, 0, 0]),
}


def cli(*args):
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return r


def field(shape):
    """Smooth and asymmetric, so that a flip, a shift or a turn shows."""
    i, j, k = np.meshgrid(*[np.arange(n, dtype=np.float64) for n in shape], indexing="ij")
    return (40 * np.sin(0.35 * i) + 30 * np.cos(0.27 * j + 0.1 * k) + 2.0 * k + 0.5 * i * j /
            shape[0]).astype(np.float32)


def trilinear(data, x):
    """data[i, j, k] at fractional indices x (..., 3); NaN outside the voxel centres' box."""
    dims = np.array(data.shape)
    eps = 1e-6
    inside = np.all((x >= -eps) & (x <= dims - 1 + eps), axis=-1)
    i0 = np.clip(np.floor(x).astype(int), 0, np.maximum(dims - 2, 0))
    f = np.clip(x - i0, 0, 1)
    out = np.zeros(x.shape[:-1])
    for corner in range(8):
        w = np.ones(x.shape[:-1])
        idx = []
        for a in range(3):
            up = (corner >> a) & 1
            w = w * (f[..., a] if up else 1 - f[..., a])
            idx.append(np.minimum(i0[..., a] + up, dims[a] - 1))
        out += w * data[idx[0], idx[1], idx[2]]
    out[~inside] = np.nan
    return out


def numpy_slice(data, affine_ras, plane):
    """The slice at the centre, its grid from the contract: pixel = the smallest spacing,
    centres spanning the box's extent along right and down, centred."""
    affine = affine_ras.copy()
    affine[:3] = LPS @ affine[:3]
    right, down, normal = (np.array(v, float) for v in FRAMES[plane])
    last = np.array(data.shape) - 1
    corners = np.array([[a, b, c] for a in (0, last[0]) for b in (0, last[1]) for c in (0, last[2])])
    world = corners @ affine[:3, :3].T + affine[:3, 3]
    pixel = np.min(np.linalg.norm(affine[:3, :3], axis=0))
    u, v, n = world @ right, world @ down, world @ normal
    width = int(np.floor((u.max() - u.min()) / pixel + 1e-6)) + 1
    height = int(np.floor((v.max() - v.min()) / pixel + 1e-6)) + 1
    cu, cv, position = (u.max() + u.min()) / 2, (v.max() + v.min()) / 2, (n.max() + n.min()) / 2
    cols = cu + (np.arange(width) - (width - 1) / 2) * pixel
    rows = cv + (np.arange(height) - (height - 1) / 2) * pixel
    points = (cols[None, :, None] * right + rows[:, None, None] * down + position * normal)
    index = (points - affine[:3, 3]) @ np.linalg.inv(affine[:3, :3]).T
    return trilinear(data, index)


def rotation(z_degrees, x_degrees):
    a, b = np.radians(z_degrees), np.radians(x_degrees)
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    return rz @ rx


def affine_of(spacing, rot, origin):
    a = np.eye(4)
    a[:3, :3] = rot @ np.diag(spacing)
    a[:3, 3] = origin
    return a


CASES = {
    "axis-aligned": affine_of([0.8, 1.1, 1.6], np.eye(3), [-12, -15, -20]),
    "oblique": affine_of([0.9, 1.0, 1.3], rotation(25, 12), [-10, -18, -14]),
}


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("plane", sorted(FRAMES))
def test_slice_equals_a_numpy_reslice(tmp_path, case, plane):
    nib = pytest.importorskip("nibabel")
    data = field((30, 26, 18))
    path = str(tmp_path / "v.nii.gz")
    nib.save(nib.Nifti1Image(data, CASES[case]), path)
    lo, hi = float(data.min()), float(data.max())
    png = str(tmp_path / "s.png")
    cli("slice", path, "-o", png, "--plane", plane, "--plain", "--window", hi - lo, "--level",
        (hi + lo) / 2)
    image = volray._volray.read_image(png)
    expected = numpy_slice(data, CASES[case], plane)
    assert image.shape[:2] == expected.shape, (image.shape, expected.shape)
    grey = np.where(np.isnan(expected), 0, np.clip((expected - lo) / (hi - lo), 0, 1))
    error = np.abs(image[..., 0] - grey)
    inside = ~np.isnan(expected)
    assert inside.mean() > (0.99 if case == "axis-aligned" else 0.3)
    # Rounding to 8 bits: half a code, and a code for the float sums' order.
    assert error.max() <= 1.0 / 255 + 1e-6, (case, plane, error.max() * 255)
    assert np.all(image[..., 0] == image[..., 2])  # grey


def test_orientation_patient_left_on_the_image_right(tmp_path):
    nib = pytest.importorskip("nibabel")
    data = np.zeros((20, 20, 10), np.float32)
    # RAS index i grows to the patient's right... with this affine x_RAS = -i: i grows to
    # the left. A marker at high i (the patient's left) and high j (anterior).
    data[15:, 14:, :] = 100
    affine = np.diag([-1.0, 1.0, 1.0, 1.0])
    path = str(tmp_path / "m.nii.gz")
    nib.save(nib.Nifti1Image(data, affine), path)
    for convention, on_right in [("radiological", True), ("neurological", False)]:
        png = str(tmp_path / ("%s.png" % convention))
        cli("slice", path, "-o", png, "--plane", "axial", "--plain", "--convention", convention,
            "--window", 100, "--level", 50)
        image = volray._volray.read_image(png)[..., 0]
        ys, xs = np.nonzero(image > 0.5)
        h, w = image.shape
        assert (xs.mean() > w / 2) == on_right, convention
        assert ys.mean() < h / 2, "anterior is up"


def test_montage_and_its_description(tmp_path):
    nib = pytest.importorskip("nibabel")
    data = field((16, 14, 12))
    path = str(tmp_path / "v.nii.gz")
    nib.save(nib.Nifti1Image(data, np.eye(4)), path)
    png = str(tmp_path / "m.png")
    out = cli("slice", path, "-o", png, "--plane", "axial", "--montage", 5, "--size", "40x30")
    image = volray._volray.read_image(png)
    assert image.shape[:2] == (60, 120)  # 3 x 2 tiles
    assert "5 slices" in out.stdout
    description = json.loads(volray._volray.read_image_description(png))["volray_slice"]
    assert len(description["positions"]) == 5
    step = np.diff(description["positions"])
    assert np.allclose(step, step[0]) and step[0] > 0
    assert np.all(image[30:, 80:, :3] == 0)  # the sixth tile is empty


def test_the_python_slice_is_the_clis(tmp_path):
    nib = pytest.importorskip("nibabel")
    data = field((30, 26, 18))
    affine = CASES["oblique"]
    path = str(tmp_path / "v.nii.gz")
    nib.save(nib.Nifti1Image(data, affine), path)
    png = str(tmp_path / "cli.png")
    cli("slice", path, "-o", png, "--plane", "coronal", "--montage", 4, "--size", "48x40",
        "--plain", "--convention", "neurological")
    from_path = volray.slice(path, plane="coronal", count=4, size=(48, 40),
                             convention="neurological")
    from_nibabel = volray.slice(nib.load(path), plane="coronal", count=4, size=(48, 40),
                                convention="neurological")
    assert from_path.shape == (80, 96, 4) and from_path.dtype == np.float32
    assert np.max(np.abs(from_path - volray._volray.read_image(png))) <= 1 / 255 + 1e-6
    assert np.max(np.abs(from_path - from_nibabel)) <= 1 / 255 + 1e-6
    grid = from_path.info["volray_slice"]
    assert grid["plane"] == "coronal" and len(grid["positions"]) == 4
    assert grid["right"] == [-1, 0, 0]  # neurological: the patient's left on the left
    with pytest.raises(volray.Error, match="plane"):
        volray.slice(path, plane="oblique")
    with pytest.raises(volray.Error, match="slice_window|slice-window"):
        volray.slice(path, slice_window=-1, slice_level=0)
