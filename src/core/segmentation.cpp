// 3D Slicer's segmentations (.seg.nrrd, CONTRACT §12): the label table in the NRRD
// header, its segments by layer (the components of a 4D file).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/labels.hpp"

namespace volray {

namespace {

// 3D Slicer's segmentation (.seg.nrrd): the NRRD header's key/value pairs name each
// segment: SegmentN_Name, SegmentN_Color (three numbers in [0, 1]), SegmentN_LabelValue
// (older files: N + 1), SegmentN_Layer (the component of a 4D file's first axis that holds
// it: segments may overlap across layers). The voxels are the NRRD's (io reads them).
struct Segment {
  LabelEntry entry;
  int layer = 0;
};

std::vector<Segment> readSegments(const std::string& path) {
  requireRegularFile(path, "a segmentation");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the segmentation");
  std::string line;
  std::getline(in, line);
  if (line.rfind("NRRD000", 0) != 0) throw Error(path, "not a NRRD file (no NRRD000x magic)");
  std::map<int, Segment> segments;
  std::size_t bytes = line.size();
  int lineNumber = 1;
  while (std::getline(in, line) && bytes < 1 << 20) {  // headers end at a blank line
    bytes += line.size() + 1;
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) break;
    std::size_t sep = line.find(":=");
    if (line.rfind("Segment", 0) != 0 || sep == std::string::npos) continue;
    std::size_t underscore = line.find('_');
    if (underscore == std::string::npos || underscore > sep) continue;
    int n = std::atoi(line.substr(7, underscore - 7).c_str());
    std::string key = line.substr(underscore + 1, sep - underscore - 1),
                value = line.substr(sep + 2);
    std::string where = path + ":" + std::to_string(lineNumber);
    LabelEntry& e = segments[n].entry;
    if (e.name.empty() && e.value == 0) e.value = n + 1;
    std::istringstream v(value);
    if (key == "Name") {
      e.name = value;
    } else if (key == "Color") {
      glm::dvec3 c;
      if (!(v >> c.r >> c.g >> c.b) || glm::any(glm::lessThan(c, glm::dvec3(0))) ||
          glm::any(glm::greaterThan(c, glm::dvec3(1))))
        throw Error(where, "Segment" + std::to_string(n) + "_Color needs three numbers in [0, 1]");
      e.color = c;
    } else if (key == "LabelValue") {
      double x = 0;
      if (!(v >> x) || x != std::floor(x) || x < 0 || x > kMaxLabelValue)
        throw Error(where, "Segment" + std::to_string(n) +
                               "_LabelValue must be an integer in [0, " +
                               std::to_string(kMaxLabelValue) + "]");
      e.value = int(x);
    } else if (key == "Layer") {
      double x = 0;
      if (!(v >> x) || x != std::floor(x) || x < 0 || x > 255)
        throw Error(where, "Segment" + std::to_string(n) + "_Layer must be an integer in [0, 255]");
      segments[n].layer = int(x);
    }
  }
  if (segments.empty()) throw Error(path, "a .seg.nrrd that names no segments (no SegmentN_Name)");
  std::vector<Segment> all;
  for (auto& [n, s] : segments) {
    if (s.entry.name.empty()) s.entry.name = "Segment" + std::to_string(n);
    for (const Segment& o : all)
      if (o.layer == s.layer && o.entry.value == s.entry.value)
        throw Error(path, "two segments of layer " + std::to_string(s.layer) +
                              " share label value " + std::to_string(s.entry.value));
    all.push_back(s);
  }
  return all;
}

}  // namespace

LabelTable readSegmentationTable(const std::string& path, int layer) {
  std::vector<Segment> segments = readSegments(path);
  LabelTable t;
  std::set<int> layers;
  for (const Segment& s : segments) {
    if (s.layer == layer) t.entries.push_back(s.entry);
    layers.insert(s.layer);
  }
  t.reading =
      "3D Slicer segmentation (.seg.nrrd header: SegmentN_Name, _Color, _LabelValue, _Layer)";
  if (layers.size() > 1 || !layers.count(layer))
    t.reading += "; layer " + std::to_string(layer) +
                 "'s segments (its layers: " + std::to_string(*layers.rbegin() + 1) +
                 ", each a component of the file, rendered as a label map of its own)";
  return t;
}

std::vector<std::vector<int>> segmentationLayers(const std::string& path) {
  std::vector<std::vector<int>> layers;
  for (const Segment& s : readSegments(path)) {
    if (int(layers.size()) <= s.layer) layers.resize(std::size_t(s.layer) + 1);
    layers[std::size_t(s.layer)].push_back(s.entry.value);
  }
  for (auto& values : layers) std::sort(values.begin(), values.end());
  return layers;
}

}  // namespace volray
