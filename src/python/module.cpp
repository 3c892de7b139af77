// volray's Python bindings (pybind11): the library's own types and calls, no logic of
// their own. The package python/volray/ turns numpy arrays, nibabel and SimpleITK images
// and keyword settings into these calls; every setting goes through the scene's patch and
// parser (core/scene_patch.hpp, Scene::parse), so a keyword obeys the flag's rule and
// message. C++ errors become volray.Error with the CLI's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <type_traits>

#include "core/error.hpp"
#include "core/figure.hpp"
#include "core/frame.hpp"
#include "core/paths.hpp"
#include "core/reference.hpp"
#include "core/scene.hpp"
#include "gl/context.hpp"
#include "io/annotate.hpp"
#include "io/image_compare.hpp"
#include "io/image_io.hpp"
#include "io/scene_volumes.hpp"
#include "io/slice_image.hpp"
#include "io/volume_reader.hpp"
#include "render/accuracy_search.hpp"
#include "render/raycaster.hpp"

namespace py = pybind11;

namespace volray {
namespace {

using Settings = std::vector<std::pair<std::string, std::string>>;
// The voxels of an array of type T, indexed [i, j, k] in Fortran order (i fastest): integer
// data spanning at most 65536 steps straight into 16-bit codes (value = codeOrigin + code:
// two bytes a voxel, no float copy between), anything else into floats.
template <class T>
void fill(Volume& v, const T* src, std::size_t n, ScalarType type) {
  v.storedType = type;
  if constexpr (std::is_integral_v<T>) {
    if (n == 0) return;  // finalize() names the empty grid
    auto [lo, hi] = std::minmax_element(src, src + n);
    if (double(*hi) - double(*lo) <= Volume::kCodeSpan) {
      v.codeOrigin = double(*lo);
      v.codes.resize(n);
      for (std::size_t k = 0; k < n; ++k) v.codes[k] = std::uint16_t(src[k] - *lo);
      return;
    }
  }
  std::vector<float>& floats = v.values.held();
  floats.resize(n);
  for (std::size_t k = 0; k < n; ++k) floats[k] = float(src[k]);
}

// What keeps a shared array alive: the array and whatever owns its memory (`keep`: a
// SimpleITK image, whose array view does not keep it), released holding the GIL (a volume
// may go on a thread that does not hold it).
std::shared_ptr<const void> keeper(const py::array& data, const py::object& keep) {
  auto* held = new py::tuple(py::make_tuple(data, keep));
  return std::shared_ptr<const void>(static_cast<const void*>(held), [](const void* p) {
    py::gil_scoped_acquire gil;
    delete static_cast<const py::tuple*>(p);
  });
}

// A volume from a 3D array indexed [i, j, k] in Fortran order. A float32 array is shared,
// not copied (zero-copy), unless finalize() must change it: it copies arrays with NaN or
// infinite voxels (to mask them) and holds integer-valued ones as 16-bit codes. Other
// types are converted once: integer data spanning at most 65536 steps into codes, the rest
// into floats.
std::shared_ptr<Volume> volumeFromArray(const py::array& data, const std::string& source,
                                        const py::object& keep) {
  if (data.ndim() != 3)
    throw Error(source, "expected a 3D array, got " + std::to_string(data.ndim()) + "D");
  if (!(data.flags() & py::array::f_style) && data.size() > 1)
    throw Error(source, "expected an array in Fortran order (i fastest)");
  auto v = std::make_shared<Volume>();
  v->dims = {int(data.shape(0)), int(data.shape(1)), int(data.shape(2))};
  std::size_t n = std::size_t(data.size());
  auto is = [&](auto tag) { return py::isinstance<py::array_t<decltype(tag)>>(data); };
  if (is(std::uint8_t{}) || is(bool{}))
    fill(*v, static_cast<const std::uint8_t*>(data.data()), n, ScalarType::u8);
  else if (is(std::int8_t{}))
    fill(*v, static_cast<const std::int8_t*>(data.data()), n, ScalarType::i8);
  else if (is(std::uint16_t{}))
    fill(*v, static_cast<const std::uint16_t*>(data.data()), n, ScalarType::u16);
  else if (is(std::int16_t{}))
    fill(*v, static_cast<const std::int16_t*>(data.data()), n, ScalarType::i16);
  else if (is(std::uint32_t{}))
    fill(*v, static_cast<const std::uint32_t*>(data.data()), n, ScalarType::u32);
  else if (is(std::int32_t{}))
    fill(*v, static_cast<const std::int32_t*>(data.data()), n, ScalarType::i32);
  else if (is(float{}) && n > 0) {
    v->storedType = ScalarType::f32;
    v->values =
        FloatVoxels::sharing({static_cast<const float*>(data.data()), n}, keeper(data, keep));
  } else if (is(float{}))
    fill(*v, static_cast<const float*>(data.data()), n, ScalarType::f32);
  else if (is(double{}))
    fill(*v, static_cast<const double*>(data.data()), n, ScalarType::f64);
  else
    throw Error(source,
                "an array of this type is not a scalar field (booleans, integers of up to 32 bits, "
                "floats)");
  return v;
}

std::shared_ptr<Volume> fromGrid(const py::array& data, std::array<double, 3> spacing,
                                 std::array<double, 3> origin,
                                 std::array<std::array<double, 3>, 3> direction,
                                 const std::string& source, const py::object& keep) {
  auto v = volumeFromArray(data, source, keep);
  v->spacing = {spacing[0], spacing[1], spacing[2]};
  v->origin = {origin[0], origin[1], origin[2]};
  for (int c = 0; c < 3; ++c)  // rows of the matrix as given; column c is axis c (ITK's)
    v->direction[c] = glm::dvec3(direction[0][c], direction[1][c], direction[2][c]);
  v->finalize(source);
  return v;
}

std::shared_ptr<Volume> fromAffine(const py::array& data,
                                   std::array<std::array<double, 4>, 4> affine,
                                   const std::string& source, const py::object& keep) {
  auto v = volumeFromArray(data, source, keep);
  glm::dmat4 m(1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = affine[r][c];
  setGridFromRasAffine(*v, m, source);
  v->finalize(source);
  return v;
}

// The scene (its JSON text) with the keyword settings patched in, parsed once; a keyword
// that is not a setting, or a value the field refuses, names the keyword.
Scene sceneOf(const std::string& json, const std::string& source, const std::string& baseDir,
              const Settings& settings) {
  Json j = parseJson(json, source);
  ScenePatch patch;
  for (const auto& [name, text] : settings) {
    const SettingKey* key = findSettingKey(name);
    std::string origin = "keyword " + name;
    if (!key) throw Error(origin, "is not a scene setting (one of " + settingKeyNames() + ")");
    patch.set(*key, text, origin);
  }
  patch.applyTo(j);
  return Scene::parse(j, source, baseDir, &patch.origins());
}

// The scene's volumes after the first: those Python holds in memory (by their placeholder
// paths), the others read from their files once (`files`).
using Memory = std::map<std::string, std::shared_ptr<Volume>>;
std::vector<std::shared_ptr<const Volume>> layersOf(const Scene& scene, const Memory& memory,
                                                    LayerVolumes& files) {
  LayerVolumes cache = files;
  for (const auto& [path, v] : memory) cache[path] = v;
  auto layers = readLayers(scene, &cache);
  for (const auto& [key, v] : cache)
    if (!memory.count(key)) files[key] = v;
  return layers;
}

py::array_t<float> toArray(const Image& image) {
  py::array_t<float> out({image.height, image.width, 4});
  std::memcpy(out.mutable_data(), image.pixels.data(), image.pixels.size() * sizeof(glm::vec4));
  return out;
}

Image fromArray(py::array_t<float, py::array::c_style | py::array::forcecast> a,
                const std::string& what) {
  if (a.ndim() != 3 || (a.shape(2) != 4 && a.shape(2) != 3))
    throw Error(what, "expected an (H, W, 4) or (H, W, 3) image array");
  Image im(int(a.shape(1)), int(a.shape(0)));
  auto r = a.unchecked<3>();
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i)
      im.at(i, j) = {r(j, i, 0), r(j, i, 1), r(j, i, 2), a.shape(2) == 4 ? r(j, i, 3) : 1.0f};
  return im;
}

// The GL context and the last uploaded volume, kept across calls (one per thread: a GL
// context is current on the thread that made it).
class Renderer {
 public:
  explicit Renderer(const std::string& backend)
      : context_(GlContext::create(backendFromString(backend))), raycaster_(*context_) {}
  // Several Renderers share a thread: each makes its own context current before it touches
  // GL, and before its GL objects are deleted.
  ~Renderer() { context_->makeCurrent(); }
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The image, a JSON text of what was rendered (the frame, the --max-error choice), and
  // with the scene's annotations (CONTRACT §14) the annotated figure, else None; `name`
  // fills a label's {name}.
  py::tuple render(const std::shared_ptr<Volume>& volume, const std::string& json,
                   const std::string& source, const std::string& baseDir, const Settings& settings,
                   const Memory& memory, const std::string& name) {
    Scene scene = sceneOf(json, source, baseDir, settings);
    Image image;
    Json info;
    std::optional<Figure> figure;
    {
      py::gil_scoped_release release;
      context_->makeCurrent();
      Frame frame = resolve(scene, *volume, layersOf(scene, memory, files_));
      if (uploaded_ != volume || format_ != frame.settings().textureFormat) {
        raycaster_.upload(*volume, frame.settings().textureFormat);
        uploaded_ = volume;
        format_ = frame.settings().textureFormat;
        ++uploads_;
      }
      // Laid out first: what cannot be drawn costs no frame.
      if (scene.annotations.any()) figure = sceneFigure(scene, frame, volume->units, name, 0);
      AccuracyChoice accuracy;
      frame = frameForMaxError(raycaster_, frame, *volume, &accuracy);
      image = raycaster_.render(frame);
      info = {{"frame", frame.toJson()},
              {"frame_ms", raycaster_.lastFrameMs()},
              {"renderer", context_->renderer()}};
      if (frame.settings().maxError) info["max_error"] = accuracy.toJson();
      if (figure) info["annotations"] = annotationsJson(scene.annotations);
    }
    py::object drawn = py::none();
    if (figure) drawn = toArray(drawFigure(image, *figure));
    return py::make_tuple(toArray(image), info.dump(), drawn);
  }
  int uploads() const { return uploads_; }

 private:
  std::unique_ptr<GlContext> context_;
  Raycaster raycaster_;
  std::shared_ptr<Volume> uploaded_;  // kept alive while its texture is
  LayerVolumes files_;                // the layers read from files, by path
  TextureFormat format_ = TextureFormat::automatic;
  int uploads_ = 0;
};

py::array_t<float> reference(const std::shared_ptr<Volume>& volume, const std::string& json,
                             const std::string& source, const std::string& baseDir,
                             const Settings& settings, const Memory& memory, double tolerance) {
  Scene scene = sceneOf(json, source, baseDir, settings);
  LayerVolumes files;
  ReferenceOptions options;
  options.tolerance = tolerance;
  checkReferenceOptions(options);
  Image image;
  {
    py::gil_scoped_release release;
    image =
        renderReference(*volume, resolve(scene, *volume, layersOf(scene, memory, files)), options)
            .image;
  }
  return toArray(image);
}

// volray.slice: the slice or montage `volray slice` writes (io/slice_image.hpp), and its
// description (the grid).
py::tuple slice(const std::shared_ptr<Volume>& volume, const std::string& json,
                const std::string& source, const std::string& baseDir, const Settings& settings,
                const Memory& memory, const std::string& planeName, std::vector<double> positions,
                int count, std::pair<int, int> size, bool annotate) {
  Scene scene = sceneOf(json, source, baseDir, settings);
  auto plane = enumFromName<SlicePlane>(planeName);
  if (!plane) throw Error("plane", "\"" + planeName + "\" is not " + enumChoices<SlicePlane>(", "));
  if (count < 1 || count > 400) throw Error("count", "must be in [1, 400]");
  for (int n : {size.first, size.second})
    if (n != 0 && (n < 2 || n > 8192))
      throw Error("size", "must be (W, H) within 2..8192, or none for the extent's own");
  for (double p : positions)
    if (!std::isfinite(p)) throw Error("position", "must be finite mm");
  SliceFrame frame = sliceFrame(*plane, scene.slices.convention, scene.slices.align, *volume);
  if (positions.empty())
    positions = count > 1 ? evenlySpacedPositions(*volume, frame, count)
                          : std::vector<double>{defaultSlicePosition(scene, *volume, *plane)};
  SliceRequest request{*plane, positions, {size.first, size.second}, annotate};
  LayerVolumes files;
  std::vector<std::shared_ptr<const Volume>> layers = layersOf(scene, memory, files);
  SliceShot shot;
  {
    py::gil_scoped_release release;
    shot = drawSlices(scene, *volume, layers, request);
  }
  return py::make_tuple(toArray(shot.image), shot.description.dump());
}

py::dict compare(py::array_t<float> a, py::array_t<float> b) {
  ImageDifference d = compareImages(fromArray(a, "a"), fromArray(b, "b"));
  py::dict out;
  out["rmse"] = d.rmse;
  out["psnr"] = d.psnr;
  out["max_error"] = d.maxError;
  out["max_at"] = py::make_tuple(d.maxX, d.maxY);
  out["share_above_1_255"] = d.shareAbove1;
  out["share_above_8_255"] = d.shareAbove8;
  out["ssim"] = d.ssim;
  return out;
}

}  // namespace
}  // namespace volray

PYBIND11_MODULE(_volray, m) {
  using namespace volray;
  m.doc() = "volray's engine (the package volray wraps it; use that)";
  static py::exception<Error> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const std::exception& e) {
      error(e.what());
    }
  });
  py::class_<Volume, std::shared_ptr<Volume>>(m, "Volume")
      .def_static(
          "read",
          [](const std::string& path) { return std::make_shared<Volume>(readVolume(path)); },
          py::call_guard<py::gil_scoped_release>())
      .def_static("from_grid", &fromGrid, py::arg("data"), py::arg("spacing"), py::arg("origin"),
                  py::arg("direction"), py::arg("source"), py::arg("keep") = py::none())
      .def_static("from_affine", &fromAffine, py::arg("data"), py::arg("affine"), py::arg("source"),
                  py::arg("keep") = py::none())
      .def_property_readonly("shares_memory", [](const Volume& v) { return v.values.isShared(); })
      .def_property_readonly("dims",
                             [](const Volume& v) {
                               return std::array<int, 3>{v.dims.x, v.dims.y, v.dims.z};
                             })
      .def_property_readonly("spacing",
                             [](const Volume& v) {
                               return std::array<double, 3>{v.spacing.x, v.spacing.y, v.spacing.z};
                             })
      .def_property_readonly("origin",
                             [](const Volume& v) {
                               return std::array<double, 3>{v.origin.x, v.origin.y, v.origin.z};
                             })
      .def_property_readonly("direction",
                             [](const Volume& v) {
                               std::array<std::array<double, 3>, 3> d;
                               for (int r = 0; r < 3; ++r)
                                 for (int c = 0; c < 3; ++c) d[r][c] = v.direction[c][r];
                               return d;
                             })
      .def_property_readonly(
          "value_range",
          [](const Volume& v) { return std::pair<double, double>(v.minValue, v.maxValue); })
      .def_property_readonly("units", [](const Volume& v) { return v.units; });
  py::class_<Renderer>(m, "Renderer")
      .def(py::init<const std::string&>())
      .def("render", &Renderer::render)
      .def_property_readonly("uploads", &Renderer::uploads);
  m.def("reference", &reference);
  m.def("slice", &slice);
  m.def("compare", &compare);
  m.def("write_image",
        [](const std::string& path, py::array_t<float> image, const std::string& description) {
          writeImage(path, fromArray(image, path), description);
        });
  m.def("volume_stem", &volumeStem);
  m.def("read_image", [](const std::string& path) { return toArray(readImage(path)); });
  m.def("read_image_description", &readImageDescription);
  m.def("check_scene",
        [](const std::string& json, const std::string& source, const std::string& baseDir) {
          return sceneOf(json, source, baseDir, {}).toJson().dump();
        });
}
