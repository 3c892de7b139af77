# The README's Python example, as it is there (run from the repository root with the module
# importable: PYTHONPATH=build/python build/python-venv/bin/python tools/figures/python_example.py).
import volray, nibabel
mri = nibabel.load("data/mri/ch2better.nii.gz")
image = volray.render(mri, tf="mri-t1-brain", shading="blinn-phong", azimuth=30, size=(384, 384))
print(image.shape, image.dtype, f"{image.info['frame_ms']:.0f} ms")
image.save("data/readme/python_brain.png")
