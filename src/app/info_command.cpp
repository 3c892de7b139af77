// volray info INPUT [--json]: what a user checks before rendering.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/scene_flags.hpp"
#include "core/json_fields.hpp"
#include "core/labels.hpp"
#include "core/paths.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"

namespace volray {

namespace {

bool isImageFile(const std::string& path) {
  std::string ext = lowerExtension(path);
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".exr";
}

// An image volray wrote says what it is (its ImageDescription: the frame, and what
// --max-error achieved).
void runImageInfo(const std::string& path, bool json) {
  Image image = readImage(path);
  std::string text = readImageDescription(path);
  Json description = Json::parse(text, nullptr, false);
  bool ours = description.is_object() &&
              (description.contains("volray_frame") || description.contains("volray_reference") ||
               description.contains("volray_error_image"));
  if (json) {
    Json j = {{"file", path}, {"width", image.width}, {"height", image.height}};
    j["description"] = ours ? description : Json(text);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("file        %s\n", path.c_str());
  std::printf("image       %d x %d\n", image.width, image.height);
  if (!ours) {
    std::printf("description %s\n", text.empty() ? "(none: not written by volray)" : text.c_str());
    return;
  }
  if (description.contains("volray_error_image")) {
    const Json& e = description["volray_error_image"];
    std::printf("error image |%s - %s| per pixel, white at %.4g\n", e.value("a", "?").c_str(),
                e.value("b", "?").c_str(), e.value("white", 0.0));
    return;
  }
  if (description.contains("volray_reference")) {
    const Json& r = description["volray_reference"];
    if (description.contains("volray_reference_error"))
      std::printf("reference   the error estimate of %s\n",
                  description["volray_reference_error"].value("of", "?").c_str());
    std::printf("reference   CPU integrator, tolerance %.3g: error estimate max %.3g, mean %.3g\n",
                r.value("tolerance", 0.0), r.value("max_error_estimate", 0.0),
                r.value("mean_error_estimate", 0.0));
    if (!description.contains("volray_frame")) return;
  }
  const Json& frame = description["volray_frame"];
  const Json& render = frame["render"];
  std::printf("rendered    step %.4g mm, %s, %s, shading %s\n", frame.value("step_mm", 0.0),
              render.value("classification", "?").c_str(), render.value("blend", "?").c_str(),
              render["shading"].value("model", "?").c_str());
  if (description.contains("max_error")) {
    const Json& m = description["max_error"];
    std::printf("max error   target %.4g: estimated RMSE %.4g (order %.2f)%s\n",
                render.value("max_error", 0.0), m.value("estimated_rmse", 0.0),
                m.value("order", 0.0), m.value("met", false) ? "" : ", NOT met");
  }
}

constexpr double kPercentiles[] = {0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99};

Json volumeInfoJson(const std::string& path, const Volume& v, const Histogram& h,
                    const std::vector<DicomSeries>& series) {
  Json p = Json::object();
  for (double q : kPercentiles) p[std::to_string(int(q * 100))] = h.percentile(q);
  Json dir = Json::array();
  for (int r = 0; r < 3; ++r)
    dir.push_back({v.direction[0][r], v.direction[1][r], v.direction[2][r]});
  Box b = v.bounds();
  Json j = {
      {"file", path},
      {"dims", {v.dims.x, v.dims.y, v.dims.z}},
      {"spacing", {v.spacing.x, v.spacing.y, v.spacing.z}},
      {"origin", {v.origin.x, v.origin.y, v.origin.z}},
      {"direction", dir},
      {"frame", "LPS"},
      {"anatomical_axes", v.anatomicalAxes()},
      {"bounds", {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}}},
      {"scalar_type", toString(v.storedType)},
      {"range", {v.minValue, v.maxValue}},
      {"components", v.components},
      {"component_rendered", v.componentShown < 0 ? Json("magnitude") : Json(v.componentShown)},
      {"frames", v.frames},
      {"frame_rendered", v.frameShown},
      {"non_finite",
       {{"nan", v.nanCount}, {"+inf", v.positiveInfCount}, {"-inf", v.negativeInfCount}}},
      {"histogram",
       {{"bins", h.counts.size()},
        {"lo", h.lo},
        {"hi", h.hi},
        {"counts", h.counts},
        {"percentiles", p}}},
      {"gpu_bytes", {{"r32f", v.voxelCount() * 4}, {"r16", v.voxelCount() * 2}}},
      {"warnings", v.warnings}};
  Json list = Json::array();
  for (const auto& s : series)
    list.push_back({{"uid", s.uid},
                    {"modality", s.modality},
                    {"description", s.description},
                    {"files", s.files}});
  if (!series.empty()) j["series"] = list;
  return j;
}

// 32 columns, each a bar height of the log count, in eight levels.
void printHistogram(const Histogram& h) {
  const char* bars[] = {" ", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  std::vector<double> cols(32, 0);
  for (std::size_t k = 0; k < h.counts.size(); ++k)
    cols[k * 32 / h.counts.size()] += double(h.counts[k]);
  double top = 0;
  for (double c : cols) top = std::max(top, std::log1p(c));
  for (double c : cols)
    std::printf("%s", bars[top > 0 ? int(std::round(8 * std::log1p(c) / top)) : 0]);
  std::printf("  (log count, %.5g .. %.5g)\n", h.lo, h.hi);
}

void printVolumeInfo(const std::string& path, const Volume& v, const Histogram& h) {
  Box b = v.bounds();
  std::printf("file        %s\n", path.c_str());
  std::printf("dims        %d x %d x %d (%zu voxels)\n", v.dims.x, v.dims.y, v.dims.z,
              v.voxelCount());
  std::printf("spacing     %.7g x %.7g x %.7g mm\n", v.spacing.x, v.spacing.y, v.spacing.z);
  std::printf("origin      %.6g, %.6g, %.6g mm\n", v.origin.x, v.origin.y, v.origin.z);
  for (int r = 0; r < 3; ++r)
    std::printf("%s [%8.5f %8.5f %8.5f]\n", r == 0 ? "direction  " : "           ",
                v.direction[0][r], v.direction[1][r], v.direction[2][r]);
  std::printf("axes        %s (patient frame LPS)\n", v.anatomicalAxes().c_str());
  std::printf("bounds      [%.6g, %.6g] x [%.6g, %.6g] x [%.6g, %.6g] mm\n", b.lo.x, b.hi.x, b.lo.y,
              b.hi.y, b.lo.z, b.hi.z);
  std::printf("type        %s\n", toString(v.storedType));
  if (v.components > 1)
    std::printf("components  %d per voxel, rendering %s\n", v.components,
                v.componentShown < 0 ? "their magnitude"
                                     : ("component " + std::to_string(v.componentShown)).c_str());
  if (v.frames > 1) std::printf("time points %d, rendering %d\n", v.frames, v.frameShown);
  std::printf("range       %.6g .. %.6g%s\n", v.minValue, v.maxValue,
              v.masked() ? " (finite voxels)" : "");
  if (v.masked())
    std::printf("non-finite  %zu NaN, %zu +inf, %zu -inf: rendered as empty\n", v.nanCount,
                v.positiveInfCount, v.negativeInfCount);
  std::printf("percentiles");
  for (double q : kPercentiles) std::printf(" p%d=%.5g", int(q * 100), h.percentile(q));
  std::printf("\nhistogram   ");
  printHistogram(h);
  std::printf("gpu memory  %.1f MiB as R32F, %.1f MiB as R16\n", v.voxelCount() * 4 / 1048576.0,
              v.voxelCount() * 2 / 1048576.0);
}

// A label map's labels (CONTRACT §12): given --labels or --label-table, or found (integer
// values in [0, 65535], at most 256 of them). Empty when the volume is not one.
std::vector<std::pair<int, std::size_t>> labelsOf(const Volume& v, const std::string& path,
                                                  bool asked) {
  bool looksLike = v.integerValued() && v.minValue >= 0 && v.maxValue <= kMaxLabelValue;
  if (!asked && !looksLike) return {};
  auto counts = labelCounts(v, path);  // throws for a volume that cannot be a label map
  if (!asked && counts.size() > 256) return {};
  return counts;
}

Json labelsJson(const std::vector<std::pair<int, std::size_t>>& counts, const LabelTable& table) {
  Json list = Json::array();
  for (const auto& [value, voxels] : counts) {
    Json e = {{"value", value}, {"voxels", voxels}};
    if (const LabelEntry* entry = table.find(value)) e["name"] = entry->name;
    list.push_back(e);
  }
  return list;
}

void printLabels(const std::vector<std::pair<int, std::size_t>>& counts, const LabelTable& table,
                 const std::string& tablePath) {
  std::string source = tablePath.empty() ? " (no table given: --label-table names them)"
                                         : ", table " + tablePath + " read as " + table.reading;
  std::printf("labels      %zu values%s\n", counts.size(), source.c_str());
  std::size_t unnamed = 0;
  for (const auto& [value, voxels] : counts) {
    const LabelEntry* e = table.find(value);
    if (!e && !tablePath.empty() && value != 0) ++unnamed;
    std::printf("  %6d  %10zu voxels  %s\n", value, voxels, e ? e->name.c_str() : "");
  }
  if (unnamed)
    std::printf("            %zu labels the table does not name (drawn in the palette's colours)\n",
                unnamed);
}

void runInfo(const std::string& path, bool json, const VolumeFlags& flags, bool asLabels,
             const std::string& tablePath) {
  if (isImageFile(path)) return runImageInfo(path, json);
  std::vector<DicomSeries> series;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) series = listDicomSeries(path);
  if (!json)
    for (const auto& s : series)
      std::printf("series      %s  %s, %d files%s\n", s.uid.c_str(), s.modality.c_str(), s.files,
                  s.description.empty() ? "" : (", \"" + s.description + "\"").c_str());
  Volume v = loadVolume(path, flags);
  // Without --label-table, the table the file carries (.seg.nrrd, a NIfTI's Caret extension).
  LabelTable table = tablePath.empty() ? labelTableOf(path, v)
                                       : readLabelTable(tablePath, std::max(0, v.componentShown));
  std::string tableFile = !tablePath.empty() ? tablePath : table.entries.empty() ? "" : path;
  Histogram h = v.histogram(256);
  auto labels = labelsOf(v, path, asLabels || !tableFile.empty());
  if (json) {
    Json j = volumeInfoJson(path, v, h, series);
    if (!labels.empty()) j["labels"] = labelsJson(labels, table);
    if (!tableFile.empty()) j["label_table"] = {{"path", tableFile}, {"reading", table.reading}};
    std::cout << j.dump(2) << "\n";
  } else {
    printVolumeInfo(path, v, h);
    if (!labels.empty()) printLabels(labels, table, tableFile);
  }
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto volume = std::make_shared<VolumeFlags>();
  CLI::App* sub =
      app.add_subcommand("info", "Describe a volume file, or an image volray wrote (what it is)");
  std::string formats;
  for (const auto& e : supportedVolumeExtensions()) formats += (formats.empty() ? "" : ", ") + e;
  sub->add_option("input", *path,
                  "Volume (" + formats + ") or a DICOM folder; or a .png/.tif/.exr image")
      ->required();
  sub->add_flag("--json", *json, "Print JSON");
  auto asLabels = std::make_shared<bool>(false);
  auto table = std::make_shared<std::string>();
  sub->add_flag("--labels", *asLabels,
                "The volume is a label map: list its labels with voxel counts (found by itself "
                "for integer volumes with at most 256 values)");
  sub->add_option("--label-table", *table,
                  "Name the labels from this table (FreeSurfer/Slicer .txt, .ctbl, ITK-SNAP, "
                  "MRIcron .lut); says which reading it used");
  addVolumeFlags(sub, *volume);
  return {sub, [path, json, volume, asLabels, table] {
            runInfo(*path, *json, *volume, *asLabels, *table);
          }};
}

}  // namespace volray
