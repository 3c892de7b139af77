"""volray in Python: numpy, nibabel and SimpleITK volumes in, numpy images out.

    import volray
    image = volray.render("data/cranium_ct.vti", tf="ct-bone", azimuth=30, size=(512, 512))
    image.shape        # (512, 512, 4): linear RGB and alpha = 1 - transmittance (CONTRACT §5)
    image.save("ct.png")

Settings are the scene's (CONTRACT §6) by their flag names, with ``_`` for ``-``
(``tf=``, ``step=``, ``shading=``, ``blend=``, ``azimuth=``, ``max_error=``, ...): each
goes through the same patch and parser as the command line's flag, so it obeys the same
rule and its errors name the keyword. Errors raise :class:`volray.Error` with the CLI's
one-line message.

Threads: a GL context is current on the thread that made it. :func:`render` keeps one
:class:`Renderer` per thread; share a :class:`Renderer` between threads only under a lock.
The engine releases the GIL while it renders.
"""
from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _volray

Error = _volray.Error
__all__ = ["Error", "Volume", "Scene", "Image", "Renderer", "Animation", "render",
           "reference", "slice", "compare", "orbit", "batch", "cli_path"]

# The scene's volume paths of volumes held in memory (absolute, so no folder is prefixed).
_SLOT = "/(volray in-memory volume {})"


class Volume:
    """A scalar field on a uniform grid, in volray's LPS world (CONTRACT §1)."""

    def __init__(self, engine: "_volray.Volume"):
        self._engine = engine

    @staticmethod
    def read(path: Union[str, os.PathLike]) -> "Volume":
        """Any format the CLI reads (NIfTI, NRRD, MetaImage, VTK, DICOM folders, ...)."""
        return Volume(_volray.Volume.read(os.fspath(path)))

    @staticmethod
    def from_array(array: Any, *, spacing: Sequence[float] = (1, 1, 1),
                   origin: Sequence[float] = (0, 0, 0),
                   direction: Optional[Any] = None,
                   affine: Optional[Any] = None, _keep: Any = None) -> "Volume":
        """A 3D array indexed [i, j, k], with its grid in LPS (spacing mm, origin mm,
        direction: a 3x3 matrix whose column c is index axis c, as ITK's), or an
        ``affine``: a 4x4 matrix from index to RAS mm, as nibabel's.

        A float32 array in Fortran order (i fastest; nibabel's are) whose voxels are
        finite and not all whole numbers is shared, not copied (``shares_memory`` says
        so): change it afterwards and the volume's value range no longer describes it, so
        make a new Volume after editing the array. Other arrays are copied once into the
        engine's storage: 16-bit codes for integer data within 65536 steps (two bytes a
        voxel), float32 otherwise, and a float32 copy where NaN or infinite voxels are
        masked (CONTRACT §11)."""
        data = np.asarray(array)
        if data.ndim != 3:
            raise Error(f"volume: expected a 3D array, got shape {data.shape}")
        if data.dtype.kind not in "biuf":
            raise Error(f"volume: an array of {data.dtype} is not a scalar field (give "
                        "booleans, integers or floats)")
        # Fortran order (i fastest) without a copy where it is so already (nibabel's
        # arrays); 64-bit integers become floats; the engine shares float32 arrays and
        # copies the others once into its storage (see above).
        if data.dtype.kind in "iu" and data.dtype.itemsize > 4:
            data = data.astype(np.float64)
        data = np.asfortranarray(data)
        if affine is not None:
            return Volume(_volray.Volume.from_affine(data, np.asarray(affine, float).tolist(),
                                                     "array", _keep))
        d = np.eye(3) if direction is None else np.asarray(direction, float).reshape(3, 3)
        return Volume(_volray.Volume.from_grid(data, list(map(float, spacing)),
                                               list(map(float, origin)), d.tolist(), "array",
                                               _keep))

    dims = property(lambda self: tuple(self._engine.dims))
    spacing = property(lambda self: tuple(self._engine.spacing))
    origin = property(lambda self: tuple(self._engine.origin))
    direction = property(lambda self: np.array(self._engine.direction))
    value_range = property(lambda self: tuple(self._engine.value_range))
    units = property(lambda self: self._engine.units)
    # True where the voxels are the caller's array itself, not a copy (from_array).
    shares_memory = property(lambda self: self._engine.shares_memory)

    def __repr__(self) -> str:
        return (f"volray.Volume(dims={self.dims}, spacing={self.spacing}, "
                f"range={self.value_range})")


def as_volume(volume: Any, **grid: Any) -> Volume:
    """A path, a volray.Volume, a nibabel image (its affine honoured, RAS to LPS), a
    SimpleITK image (spacing, origin, direction) or a numpy array with ``spacing=``,
    ``origin=``, ``direction=`` or ``affine=``."""
    if isinstance(volume, Volume):
        return volume
    if isinstance(volume, (str, os.PathLike)):
        return Volume.read(volume)
    if hasattr(volume, "affine") and hasattr(volume, "dataobj"):  # nibabel
        return Volume.from_array(np.asanyarray(volume.dataobj), affine=volume.affine)
    if hasattr(volume, "GetSpacing") and hasattr(volume, "GetDirection"):  # SimpleITK
        import SimpleITK as sitk  # noqa: import only for SimpleITK's own images
        if volume.GetDimension() != 3 or volume.GetNumberOfComponentsPerPixel() != 1:
            raise Error("volume: a SimpleITK image of one component in 3D is expected")
        array = sitk.GetArrayViewFromImage(volume).transpose(2, 1, 0)  # [k, j, i] -> [i, j, k]
        # The view does not keep the image alive: the volume does, while it shares it.
        return Volume.from_array(array, spacing=volume.GetSpacing(), origin=volume.GetOrigin(),
                                 direction=np.array(volume.GetDirection()).reshape(3, 3),
                                 _keep=volume)
    if isinstance(volume, np.ndarray):
        return Volume.from_array(volume, **grid)
    raise Error(f"volume: cannot render a {type(volume).__name__} (give a path, an array, "
                "a nibabel or SimpleITK image, or a volray.Volume)")


class Scene:
    """A scene file's JSON (CONTRACT §6) as a dict-like object: load, edit, validate, save."""

    def __init__(self, fields: Optional[Mapping[str, Any]] = None, *,
                 source: str = "scene", base_dir: str = ""):
        self.fields = dict(fields or {})
        self.source, self.base_dir = source, base_dir

    @staticmethod
    def load(path: Union[str, os.PathLike]) -> "Scene":
        path = os.fspath(path)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise Error(f"{path}: cannot read the scene file ({e.strerror})") from None
        try:
            fields = json.loads(text)
        except ValueError as e:
            raise Error(f"{path}: not valid JSON: {e}") from None
        scene = Scene(fields, source=path, base_dir=os.path.dirname(path))
        scene.validate()
        return scene

    def __getitem__(self, key: str) -> Any:
        return self.fields[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.fields[key] = value

    def __delitem__(self, key: str) -> None:
        del self.fields[key]

    def __contains__(self, key: object) -> bool:
        return key in self.fields

    def __iter__(self):
        return iter(self.fields)

    def keys(self):
        return self.fields.keys()

    def _json(self, volume_given: bool, layer_slots: Sequence[int] = ()) -> str:
        """The JSON the engine reads: volumes held in memory named by their slots."""
        fields = json.loads(json.dumps(self.fields))  # a deep copy
        entries = fields.get("volumes")
        if isinstance(entries, list) and entries and isinstance(entries[0], dict):
            if volume_given:
                entries[0]["volume"] = _SLOT.format(0)
            for k in layer_slots:
                if k >= len(entries) or not isinstance(entries[k], dict):
                    raise Error(f"layers: the scene has no volume entry {k} to take it")
                entries[k]["volume"] = _SLOT.format(k)
        elif volume_given or "volume" not in fields:
            fields["volume"] = _SLOT.format(0)
            if layer_slots:
                raise Error("layers: the scene has no \"volumes\" entries to take them")
        return json.dumps(fields)

    def validate(self) -> dict:
        """Checks every field as the CLI does; returns the scene as volray writes it."""
        return json.loads(_volray.check_scene(self._json(False), self.source, self.base_dir))

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Validated, then written through a temporary and renamed (nothing half-written)."""
        self.validate()
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(prefix=".scene-", suffix=".json", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(self.fields, f, indent=2)
                f.write("\n")
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise

    def __repr__(self) -> str:
        return f"volray.Scene({self.fields!r})"


class Image(np.ndarray):
    """An (H, W, 4) float32 image: linear RGB and alpha; ``info`` says what was rendered;
    ``figure``, with the scene's annotations (CONTRACT §14), the annotated picture."""

    info: Optional[dict] = None
    figure: Optional[np.ndarray] = None

    def save(self, path: Union[str, os.PathLike]) -> None:
        """PNG (8-bit), TIFF (16-bit) or EXR (float RGBA), by the extension (CONTRACT §5);
        PNG and TIFF carry the annotations, EXR the render alone unless annotations.exr."""
        info = self.info or {}
        description = json.dumps({"volray_frame": info["frame"]}) if "frame" in info else \
            json.dumps(info) if "volray_slice" in info else ""
        pixels = np.asarray(self, np.float32)
        exr = os.fspath(path).lower().endswith(".exr")
        asked = info.get("annotations", {}).get("exr", False)
        if self.figure is not None and (not exr or asked):
            pixels = self.figure
        _volray.write_image(os.fspath(path), pixels, description)

    def png(self) -> bytes:
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "image.png")
            self.save(path)
            with open(path, "rb") as f:
                return f.read()

    def _repr_png_(self) -> bytes:  # Jupyter displays it (with its annotations)
        return self.png()


def _image(array: np.ndarray, info: Optional[dict]) -> Image:
    image = np.asarray(array).view(Image)
    image.info = info
    return image


def _setting_text(name: str, value: Any) -> str:
    """A keyword's value as the command line writes it (the parser checks it)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if isinstance(value, (Sequence, np.ndarray)):
        parts = [_setting_text(name, v) for v in value]
        return "x".join(parts) if name == "size" else ",".join(parts)
    raise Error(f"keyword {name}: cannot be given as {type(value).__name__}")


def _request(volume: Any, scene: Union[None, str, os.PathLike, Scene],
             settings: Mapping[str, Any], layers: Sequence[Any] = ()):
    """The volume, the scene, the settings as text, the JSON, and the volumes in memory."""
    if scene is None:
        scene = Scene()
    elif not isinstance(scene, Scene):
        scene = Scene.load(scene)
    volume_given = volume is not None
    if volume is None:
        entries = scene.fields.get("volumes")
        first = entries[0] if isinstance(entries, list) and entries and \
            isinstance(entries[0], dict) else scene.fields
        if "volume" not in first:
            raise Error("render: give a volume (or a scene that names one)")
        volume = os.path.join(scene.base_dir, first["volume"])
    memory = {}
    pairs = []
    for k, v in settings.items():
        if v is None:
            continue
        # --labels / --overlay given an array or an image: held in memory, named by a slot.
        if k in ("labels", "overlay") and not isinstance(v, (str, os.PathLike)):
            slot = _SLOT.format(100 + len(memory))
            memory[slot] = as_volume(v)._engine
            v = slot
        pairs.append((k, _setting_text(k, v)))
    for k, layer in enumerate(layers, start=1):
        memory[_SLOT.format(k)] = as_volume(layer)._engine
    text = scene._json(volume_given, range(1, len(layers) + 1))
    return volume, scene, pairs, text, memory


class Renderer:
    """Keeps the GL context and the uploaded volume across calls: a loop over views pays
    the upload once. One per thread (or shared under a lock)."""

    def __init__(self, backend: str = "osmesa"):
        self._engine = _volray.Renderer(backend)
        self._source: Any = None
        self._volume: Optional[Volume] = None

    def _volume_of(self, volume: Any, grid: Mapping[str, Any]) -> Volume:
        same = volume is self._source or (isinstance(volume, (str, os.PathLike)) and
                                          isinstance(self._source, (str, os.PathLike)) and
                                          os.fspath(volume) == os.fspath(self._source))
        if not same or grid:
            self._volume, self._source = as_volume(volume, **grid), volume
        return self._volume

    def render(self, volume: Any = None, *, scene: Union[None, str, Scene] = None,
               layers: Sequence[Any] = (), spacing=None, origin=None, direction=None,
               affine=None, **settings: Any) -> Image:
        """The image of the volume under the scene and settings; ``image.info`` holds the
        frame, its time and, with ``max_error=``, what the search chose and estimated.
        ``layers``: volumes (arrays, images, paths) for the scene's entries after the first
        (CONTRACT §12), in order; ``labels=`` and ``overlay=`` take an array or an image
        as well as a path."""
        volume, scene, pairs, text, memory = _request(volume, scene, settings, layers)
        grid = {k: v for k, v in dict(spacing=spacing, origin=origin, direction=direction,
                                       affine=affine).items() if v is not None}
        v = self._volume_of(volume, grid)
        name = _volray.volume_stem(os.fspath(volume)) \
            if isinstance(volume, (str, os.PathLike)) else "array"
        array, info, figure = self._engine.render(v._engine, text, scene.source, scene.base_dir,
                                                  pairs, memory, name)
        image = _image(array, json.loads(info))
        if figure is not None:
            image.figure = np.asarray(figure)
        return image

    @property
    def uploads(self) -> int:
        """How many times a volume was uploaded to the GPU."""
        return self._engine.uploads


_local = threading.local()


def _renderer(backend: str) -> Renderer:
    cache = _local.__dict__.setdefault("renderers", {})
    if backend not in cache:
        cache[backend] = Renderer(backend)
    return cache[backend]


def render(volume: Any = None, *, scene: Union[None, str, Scene] = None,
           backend: str = "osmesa", **settings: Any) -> Image:
    """The CLI's image of the same scene (its EXR: float RGB and alpha). ``size=(W, H)``,
    and any scene setting by name. The thread's Renderer is reused."""
    return _renderer(backend).render(volume, scene=scene, **settings)


def reference(volume: Any = None, *, scene: Union[None, str, Scene] = None,
              tolerance: float = 1e-4, **settings: Any) -> Image:
    """The CPU reference integral (volray reference): the ground truth the GPU is checked
    against, to ``tolerance`` a pixel."""
    volume, scene, pairs, text, memory = _request(volume, scene, settings,
                                                  settings.pop("layers", ()))
    v = as_volume(volume)
    return _image(_volray.reference(v._engine, text, scene.source, scene.base_dir, pairs,
                                    memory, float(tolerance)), None)


def slice(volume: Any = None, *, plane: str = "axial", position: Optional[float] = None,
          count: int = 1, size: Optional[Sequence[int]] = None, annotate: bool = False,
          scene: Union[None, str, Scene] = None, **settings: Any) -> Image:
    """An axial, coronal or sagittal slice as ``volray slice`` writes it (CONTRACT §15):
    (H, W, 4) float32, alpha 1, radiological by default. ``position`` mm along the plane's
    normal (LPS z, y or x; default the scene's crosshair, else the centre), or ``count`` N
    evenly spaced slices as a montage; ``size=(W, H)`` a tile's size (default one pixel per
    smallest spacing); ``annotate`` the edges' letters, position and scale bar. Slice
    settings by their scene names: ``convention=``, ``slice_align=``, ``slice_window=`` with
    ``slice_level=``, ``slice_tf_colors=`` (with ``tf=``), ``labels=`` over it. ``info``
    holds the grid (``info["volray_slice"]``: first pixel, directions, pixel size)."""
    volume, scene, pairs, text, memory = _request(volume, scene, settings,
                                                  settings.pop("layers", ()))
    v = as_volume(volume)
    positions = [] if position is None else [float(position)]
    w, h = (0, 0) if size is None else (int(size[0]), int(size[1]))
    array, description = _volray.slice(v._engine, text, scene.source, scene.base_dir, pairs,
                                       memory, plane, positions, int(count), (w, h),
                                       bool(annotate))
    return _image(array, json.loads(description))


def compare(a: Any, b: Any) -> dict:
    """What ``volray compare`` prints: RMSE, PSNR, max error and where, shares of pixels
    above 1/255 and 8/255, SSIM (RGB; images as arrays or paths)."""
    load = lambda x: _volray.read_image(os.fspath(x)) if isinstance(x, (str, os.PathLike)) \
        else np.asarray(x, np.float32)  # noqa: E731
    return _volray.compare(load(a), load(b))


class Animation:
    """Frames that play in Jupyter (``_repr_html_``), or save as numbered images."""

    def __init__(self, frames: Sequence[Image], fps: int = 12):
        self.frames, self.fps = list(frames), fps

    def __len__(self) -> int:
        return len(self.frames)

    def __getitem__(self, k: int) -> Image:
        return self.frames[k]

    def _repr_html_(self) -> str:
        sources = ["data:image/png;base64," + base64.b64encode(f.png()).decode()
                   for f in self.frames]
        uid = f"volray{id(self):x}"
        return (f'<img id="{uid}" src="{sources[0]}"/><script>(function(){{var s='
                f'{json.dumps(sources)},k=0,i=document.getElementById("{uid}");'
                f'setInterval(function(){{k=(k+1)%s.length;i.src=s[k];}},{1000 // self.fps});'
                f'}})();</script>')


def orbit(volume: Any = None, frames: int = 36, *, scene: Union[None, str, Scene] = None,
          fps: int = 12, **settings: Any) -> Animation:
    """A full turn of `frames` views about the view-up (the scene's azimuth added), as batch's
    orbit (CONTRACT §13), through one Renderer."""
    if not 1 <= int(frames) <= 100000:
        raise Error("orbit: frames must be in [1, 100000]")
    renderer = Renderer(settings.pop("backend", "osmesa"))
    start = float(settings.pop("azimuth", 0.0))
    return Animation([renderer.render(volume, scene=scene, azimuth=start + 360.0 * k / frames,
                                      **settings) for k in range(int(frames))], fps)


def cli_path() -> str:
    """The volray program: the one installed in this package, or the build tree's."""
    here = os.path.dirname(os.path.abspath(__file__))
    bundled = os.path.join(here, "bin", "volray")
    if os.access(bundled, os.X_OK):
        return bundled
    try:
        from ._cli_path import CLI  # the build tree's (written by CMake)
        if os.access(CLI, os.X_OK):
            return CLI
    except ImportError:
        pass
    found = shutil.which("volray")
    if not found:
        raise Error("the volray program is not installed beside the module")
    return found


def batch(manifest: Union[str, os.PathLike], *, progress: bool = True, jobs: int = 1,
          resume: bool = False, args: Sequence[str] = ()) -> str:
    """``volray batch MANIFEST`` (CONTRACT §13): returns its summary line; a bar on stderr
    while it runs; a failed view or job raises volray.Error with the CLI's message."""
    cmd = [cli_path(), "batch", os.fspath(manifest), "--progress", "lines",
           "--jobs", str(int(jobs))] + (["--resume"] if resume else []) + list(args)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    errors = []
    for line in proc.stderr:  # "[k/n] path (ms)" per view, "volray batch: ..." per failure
        line = line.rstrip("\n")
        if line.startswith("[") and "/" in line and progress:
            done, total = line[1:line.index("]")].split("/")
            filled = int(30 * int(done) / max(int(total), 1))
            sys.stderr.write(f"\rbatch [{'#' * filled:<30}] {done}/{total}")
            sys.stderr.flush()
        elif not line.startswith("["):
            errors.append(line)
    out = proc.stdout.read()
    code = proc.wait()
    if progress:
        sys.stderr.write("\n")
    summary = next((l for l in reversed(out.splitlines()) if " done, " in l), out.strip())
    if code != 0:
        message = errors[-1] if errors else f"volray batch exited {code}"
        raise Error(message[len("volray: "):] if message.startswith("volray: ") else message)
    return summary
