#include "core/labels.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/paths.hpp"

namespace volray {

namespace {

std::string readWhole(const std::string& path) {
  requireRegularFile(path, "a label table");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the label table");
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(path, "could not read the label table");
  return s.str();
}

// Whitespace-separated fields; a field in double quotes may hold spaces (ITK-SNAP's names).
std::vector<std::string> fieldsOf(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    if (line[i] == '"') {
      std::size_t end = line.find('"', i + 1);
      if (end == std::string::npos) end = line.size();
      fields.push_back(line.substr(i + 1, end - i - 1));
      i = end + 1;
    } else {
      std::size_t start = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      fields.push_back(line.substr(start, i - start));
    }
  }
  return fields;
}

bool parseNumber(const std::string& s, double& out) {
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(out);
}

// A line of the table: its number (1-based, for errors) and fields.
struct Line {
  int number;
  std::vector<std::string> fields;
};

// The lines that are not empty and not comments; `header` gets the comment lines.
std::vector<Line> tableLines(const std::string& text, std::string& header) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      header += line + "\n";
      continue;
    }
    lines.push_back({n, fieldsOf(line)});
  }
  return lines;
}

class TableReader {
 public:
  explicit TableReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const Line& l, const std::string& what) const {
    throw Error(path_ + ":" + std::to_string(l.number), what);
  }
  double number(const Line& l, std::size_t k, const char* what) const {
    double v = 0;
    if (k >= l.fields.size() || !parseNumber(l.fields[k], v))
      fail(l, std::string("expected a number (") + what + ") in column " + std::to_string(k + 1));
    return v;
  }
  int value(const Line& l, std::size_t k) const {
    double v = number(l, k, "the label value");
    if (v != std::floor(v) || v < 0 || v > kMaxLabelValue)
      fail(l, "the label value must be an integer in [0, " + std::to_string(kMaxLabelValue) +
                  "], found " + l.fields[k]);
    return int(v);
  }
  double within(const Line& l, std::size_t k, double hi, const char* what) const {
    double v = number(l, k, what);
    if (v < 0 || v > hi) fail(l, std::string(what) + " must be in [0, " + readable(hi) + "]");
    return v;
  }
  void add(LabelTable& t, const Line& l, LabelEntry e) const {
    for (const LabelEntry& old : t.entries)
      if (old.value == e.value) fail(l, "label " + std::to_string(e.value) + " is listed twice");
    t.entries.push_back(std::move(e));
  }

 private:
  std::string path_;
};

void sortEntries(LabelTable& t) {
  std::sort(t.entries.begin(), t.entries.end(),
            [](const LabelEntry& a, const LabelEntry& b) { return a.value < b.value; });
}

// "value name R G B A" with 0-255 colours; A an opacity (alpha) or a transparency.
LabelTable readColumns(const std::string& path, const std::vector<Line>& lines,
                       bool alphaIsOpacity) {
  TableReader r(path);
  LabelTable t;
  for (const Line& l : lines) {
    if (l.fields.size() < 6) r.fail(l, "expected \"value name R G B A\"");
    LabelEntry e;
    e.value = r.value(l, 0);
    e.name = l.fields[1];
    for (int c = 0; c < 3; ++c) e.color[c] = r.within(l, 2 + c, 255, "a colour") / 255;
    double a = r.within(l, 5, 255, "the fourth number") / 255;
    e.opacity = alphaIsOpacity ? a : 1 - a;
    r.add(t, l, std::move(e));
  }
  return t;
}

// ITK-SNAP: IDX R G B A VIS MSH "LABEL", colours 0-255, A an opacity in [0, 1].
LabelTable readItkSnap(const std::string& path, const std::vector<Line>& lines) {
  TableReader r(path);
  LabelTable t;
  for (const Line& l : lines) {
    if (l.fields.size() < 8) r.fail(l, "expected IDX R G B A VIS MSH \"LABEL\" (ITK-SNAP)");
    LabelEntry e;
    e.value = r.value(l, 0);
    for (int c = 0; c < 3; ++c) e.color[c] = r.within(l, 1 + c, 255, "a colour") / 255;
    e.opacity = r.within(l, 4, 1, "the opacity (ITK-SNAP's transparency column)");
    e.visible = r.within(l, 5, 1, "VIS") != 0;
    e.name = l.fields[7];
    r.add(t, l, std::move(e));
  }
  t.reading = "ITK-SNAP label description (the A column an opacity in [0, 1])";
  return t;
}

// MRIcron's names: "value name [more]".
std::map<int, std::string> readNames(const std::string& path, const std::vector<Line>& lines) {
  TableReader r(path);
  std::map<int, std::string> names;
  for (const Line& l : lines) {
    if (l.fields.size() < 2) r.fail(l, "expected \"value name\"");
    int v = r.value(l, 0);
    if (!names.emplace(v, l.fields[1]).second)
      r.fail(l, "label " + std::to_string(v) + " is listed twice");
  }
  return names;
}

std::string beside(const std::string& path, const std::string& extension) {
  return std::filesystem::path(path).replace_extension(extension).string();
}

// MRIcron .lut: the last 768 bytes, 256 reds, then greens, then blues.
LabelTable readMricronLut(const std::string& path) {
  std::string bytes = readWhole(path);
  if (bytes.size() < 768)
    throw Error(path, "an MRIcron .lut holds 768 bytes (256 reds, greens, blues); this one has " +
                          std::to_string(bytes.size()));
  const auto* rgb = reinterpret_cast<const unsigned char*>(bytes.data() + bytes.size() - 768);
  std::map<int, std::string> names;
  std::string namesPath = beside(path, ".txt");
  if (std::filesystem::is_regular_file(namesPath)) {
    std::string header;
    names = readNames(namesPath, tableLines(readWhole(namesPath), header));
  }
  LabelTable t;
  for (int v = 1; v < 256; ++v) {
    LabelEntry e;
    e.value = v;
    e.color = glm::dvec3(rgb[v], rgb[256 + v], rgb[512 + v]) / 255.0;
    auto it = names.find(v);
    // A .lut always has 256 colours; with names beside it, only the named labels exist.
    if (!names.empty() && it == names.end()) continue;
    e.name = it != names.end() ? it->second : "label " + std::to_string(v);
    t.entries.push_back(std::move(e));
  }
  t.reading = "MRIcron .lut (last 768 bytes: 256 reds, greens, blues)" +
              std::string(names.empty() ? ", no names beside it" : ", names from " + namesPath);
  return t;
}

bool mentions(const std::string& text, const char* word) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return lower.find(word) != std::string::npos;
}

LabelTable readText(const std::string& path) {
  std::string header;
  std::vector<Line> lines = tableLines(readWhole(path), header);
  if (lines.empty()) throw Error(path, "the label table lists no labels");
  if (mentions(header, "itk-snap") || mentions(header, "label description"))
    return readItkSnap(path, lines);
  std::size_t columns = lines.front().fields.size();
  if (columns < 6) {  // names only (MRIcron's .txt): colours from the .lut beside it
    std::map<int, std::string> names = readNames(path, lines);
    std::string lutPath = beside(path, ".lut");
    LabelTable t;
    if (std::filesystem::is_regular_file(lutPath)) {
      t = readMricronLut(lutPath);
    } else {
      for (const auto& [v, name] : names) t.entries.push_back({v, name, paletteColor(v)});
      t.reading = "MRIcron names (value name), colours from volray's palette";
    }
    return t;
  }
  // FreeSurfer's LUT and Slicer's .txt share the columns; the fourth number is a
  // transparency in FreeSurfer's (0: opaque) and an alpha in Slicer's (255: opaque).
  bool freeSurfer, slicer;
  std::string why;
  freeSurfer = mentions(header, "freesurfer") ||
               mentions(std::filesystem::path(path).filename().string(), "freesurfer");
  slicer = !freeSurfer && (mentions(header, "color table file") || mentions(header, "slicer"));
  if (freeSurfer || slicer) {
    why = "by its header";
  } else {
    // By the alphas of the labels other than 0: Slicer's are mostly 255, FreeSurfer's 0.
    int opaqueAlpha = 0, zeroAlpha = 0;
    for (const Line& l : lines) {
      double v = 0, a = 0;
      if (l.fields.size() >= 6 && parseNumber(l.fields[0], v) && v != 0 &&
          parseNumber(l.fields[5], a))
        (a == 0 ? zeroAlpha : opaqueAlpha) += 1;
    }
    slicer = opaqueAlpha > zeroAlpha;
    freeSurfer = !slicer;
    why = "by its alphas (" + std::to_string(zeroAlpha) + " labels with 0, " +
          std::to_string(opaqueAlpha) + " with more)";
  }
  LabelTable t = readColumns(path, lines, slicer);
  t.reading =
      slicer ? "3D Slicer colour table (value name R G B A, A an alpha: 255 opaque), told " + why
             : "FreeSurfer LUT (value name R G B A, A a transparency: 0 opaque), told " + why;
  return t;
}

}  // namespace

const LabelEntry* LabelTable::find(int value) const {
  auto it = std::lower_bound(entries.begin(), entries.end(), value,
                             [](const LabelEntry& e, int v) { return e.value < v; });
  return it != entries.end() && it->value == value ? &*it : nullptr;
}

LabelTable LabelTable::covering(const std::vector<int>& values) const {
  LabelTable t;
  t.reading = reading.empty() ? "volray's palette" : reading;
  for (int v : values) {
    const LabelEntry* e = find(v);
    t.entries.push_back(
        e ? *e
          : LabelEntry{v, v == 0 ? "background" : "label " + std::to_string(v), paletteColor(v)});
    // Label 0 is the background (FreeSurfer's "Unknown", Slicer's "Background"): not drawn
    // unless asked for by name (labels.visible).
    if (v == 0) t.entries.back().visible = false;
  }
  return t;
}

LabelTable readLabelTable(const std::string& path, int segmentationLayer) {
  std::string ext = lowerExtension(path);
  LabelTable t;
  if (isSegmentation(path)) {
    t = readSegmentationTable(path, segmentationLayer);
  } else if (ext == ".lut") {
    t = readMricronLut(path);
  } else if (ext == ".ctbl") {
    std::string header;
    std::vector<Line> lines = tableLines(readWhole(path), header);
    if (lines.empty()) throw Error(path, "the label table lists no labels");
    t = readColumns(path, lines, true);
    t.reading = "3D Slicer colour table (.ctbl: value name R G B A, A an alpha: 255 opaque)";
  } else if (ext == ".txt" || ext == ".lut.txt" || ext.empty()) {
    t = readText(path);
  } else {
    throw Error(path,
                "not a label table volray reads (.txt: FreeSurfer, Slicer, ITK-SNAP or "
                "MRIcron names; .ctbl; .lut)");
  }
  sortEntries(t);
  return t;
}

bool isSegmentation(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return name.size() > 9 && name.compare(name.size() - 9, 9, ".seg.nrrd") == 0;
}

LabelTable parseCaretLabelTable(const std::string& xml, const std::string& source) {
  LabelTable t;
  static const std::regex attribute(R"re((\w+)="([^"]*)")re");
  for (std::size_t at = xml.find("<Label "), n = 0; at != std::string::npos && n < 100000;
       at = xml.find("<Label ", at + 1), ++n) {
    std::size_t close = xml.find('>', at), end = xml.find("</Label>", at);
    if (close == std::string::npos || end == std::string::npos || end < close)
      throw Error(source, "the NIfTI extension's label table has an unclosed <Label>");
    std::string tag = xml.substr(at, close - at), name = xml.substr(close + 1, end - close - 1);
    if (name.rfind("<![CDATA[", 0) == 0 && name.size() >= 12)
      name = name.substr(9, name.size() - 12);
    std::map<std::string, double> a;
    for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attribute);
         it != std::sregex_iterator(); ++it) {
      double v = 0;
      if (!parseNumber((*it)[2].str(), v))
        throw Error(source, "the NIfTI extension's label " + tag + ": " + (*it)[1].str() +
                                " is not a number");
      a[(*it)[1].str()] = v;
    }
    if (!a.count("Key") || a["Key"] != std::floor(a["Key"]) || a["Key"] < 0 ||
        a["Key"] > kMaxLabelValue)
      throw Error(source, "the NIfTI extension's label " + tag + " needs Key, an integer in [0, " +
                              std::to_string(kMaxLabelValue) + "]");
    LabelEntry e;
    e.value = int(a["Key"]);
    e.name = name;
    e.color =
        glm::clamp(glm::dvec3(a.count("Red") ? a["Red"] : 1, a.count("Green") ? a["Green"] : 1,
                              a.count("Blue") ? a["Blue"] : 1),
                   0.0, 1.0);
    e.opacity = std::clamp(a.count("Alpha") ? a["Alpha"] : 1.0, 0.0, 1.0);
    if (t.find(e.value))
      throw Error(source, "the NIfTI extension lists label " + std::to_string(e.value) + " twice");
    t.entries.push_back(e);
    sortEntries(t);
  }
  if (t.entries.empty()) throw Error(source, "the NIfTI extension's label table lists no labels");
  t.reading = "NIfTI header extension, Caret XML label table (as TotalSegmentator writes it)";
  return t;
}

LabelTable labelTableOf(const std::string& path, const Volume& volume) {
  if (isSegmentation(path)) return readLabelTable(path, std::max(0, volume.componentShown));
  if (!volume.labelTableText.empty()) return parseCaretLabelTable(volume.labelTableText, path);
  return {};
}

glm::dvec3 paletteColor(int value) {
  if (value == 0) return glm::dvec3(0.0);
  // Golden-angle hue steps; alternate values a little darker.
  double hue = std::fmod(value * 137.50776405003785, 360.0) / 60.0;
  double s = 0.75, v = (value % 2) ? 0.95 : 0.75;
  double c = v * s, x = c * (1 - std::abs(std::fmod(hue, 2.0) - 1)), m = v - c;
  glm::dvec3 rgb;
  switch (int(hue) % 6) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
      break;
  }
  return rgb + m;
}

std::vector<std::pair<int, std::size_t>> labelCounts(const Volume& volume,
                                                     const std::string& source) {
  std::vector<std::size_t> counts(std::size_t(kMaxLabelValue) + 1, 0);
  std::size_t n = volume.storedCount();
  for (std::size_t k = 0; k < n; ++k) {
    if (volume.masked() && !volume.finite[k]) continue;
    float v = volume.value(k);
    if (!(v >= 0 && v <= kMaxLabelValue) || v != std::floor(v))
      throw Error(source, "a label map holds integer values in [0, " +
                              std::to_string(kMaxLabelValue) + "]; voxel " + std::to_string(k) +
                              " holds " + readable(v));
    ++counts[std::size_t(v)];
  }
  std::vector<std::pair<int, std::size_t>> present;
  for (std::size_t v = 0; v < counts.size(); ++v)
    if (counts[v]) present.emplace_back(int(v), counts[v]);
  return present;
}

}  // namespace volray
