"""MINC (io/volume/minc.cpp) against nibabel's own MINC reader on nibabel's test files: the
grid volray reads (VTK's vtkMINCImageReader) is nibabel's affine in LPS, and a render of the
file equals a render of nibabel's array with its affine (to 1/255); MINC 2 is refused by
name, a cut file with the reader's error."""
import os
import subprocess

import numpy as np
import pytest

import volray

nib = pytest.importorskip("nibabel")
from nibabel.testing import data_path  # noqa: E402

LPS = np.diag([-1.0, -1.0, 1.0])
MINC1 = ["minc1_1_scale.mnc", "tiny.mnc", "minc1_4d.mnc", "minc1-no-att.mnc"]


def spatial(image):
    """nibabel's data as its three spatial axes (a 4D MINC puts time first)."""
    data = np.asarray(image.dataobj, dtype=np.float32)
    return data[0] if data.ndim == 4 else data


@pytest.mark.parametrize("name", MINC1)
def test_the_grid_is_nibabels_affine_in_lps(name):
    path = os.path.join(data_path, name)
    image = nib.load(path)
    v = volray.Volume.read(path)
    affine = image.affine
    # volray's axis a is the file's fastest-first order: nibabel's axis (2 - a).
    assert tuple(v.dims) == tuple(reversed(spatial(image).shape))
    np.testing.assert_allclose(v.origin, LPS @ affine[:3, 3], atol=1e-6)
    for a in range(3):
        step = v.spacing[a] * np.array(v.direction)[:, a]
        np.testing.assert_allclose(step, LPS @ affine[:3, 2 - a], atol=1e-6, err_msg=name)


@pytest.mark.parametrize("name", MINC1)
def test_a_render_of_the_file_equals_one_of_nibabels_array(name):
    path = os.path.join(data_path, name)
    image = nib.load(path)
    view = dict(tf="ramp", size=(48, 40), azimuth=30, elevation=15)
    from_file = volray.render(path, **view)
    from_nibabel = volray.render(spatial(image), affine=image.affine, **view)
    assert float(np.max(np.abs(from_file - from_nibabel))) <= 1 / 255, name


def test_minc2_and_a_cut_file_are_refused(tmp_path):
    with pytest.raises(volray.Error, match=r"minc2_1_scale.mnc: MINC 2 \(HDF5\) is not read"):
        volray.Volume.read(os.path.join(data_path, "minc2_1_scale.mnc"))
    with open(os.path.join(data_path, "tiny.mnc"), "rb") as f:
        data = f.read()
    cut = tmp_path / "cut.mnc"
    cut.write_bytes(data[: len(data) * 2 // 3])
    with pytest.raises(volray.Error, match="cut.mnc"):
        volray.Volume.read(str(cut))
    r = subprocess.run([volray.cli_path(), "info", str(cut)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 1 and "cut.mnc" in r.stderr and r.stderr.count("\n") == 1
