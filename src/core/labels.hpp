// Label maps (CONTRACT §12): a volume whose voxel values are categories (0 the
// background), and the table that gives each label its name, colour, opacity and
// visibility. The table formats users bring are read here, each by its own rule; the
// reading used is named in `LabelTable::reading`, which `volray info` prints.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/volume.hpp"

namespace volray {

// The largest label value a label map may hold (its GPU texture is 16-bit).
inline constexpr int kMaxLabelValue = 65535;

struct LabelEntry {
  int value = 0;
  std::string name;
  glm::dvec3 color{1.0};  // linear RGB in [0, 1]
  double opacity = 1;     // at the layer's unit distance, in [0, 1]
  bool visible = true;
  bool operator==(const LabelEntry&) const = default;
};

struct LabelTable {
  std::vector<LabelEntry> entries;  // sorted by value, values unique
  std::string reading;              // which format and rule read it, for `volray info`
  bool operator==(const LabelTable& o) const { return entries == o.entries; }

  const LabelEntry* find(int value) const;
  // The entry of every value in `values` (sorted), from this table where it has one, else
  // the palette's colour and the name "label N"; value 0, the background, not visible.
  LabelTable covering(const std::vector<int>& values) const;
};

// Reads a label table, telling its format by extension and content:
//   .lut (768 bytes or more): MRIcron, the last 768 bytes 256 reds, greens, blues; names
//        from the .txt beside it (aal.nii.lut -> aal.nii.txt) when there is one;
//   .ctbl: 3D Slicer's colour table, "value name R G B A", 0-255, A an opacity;
//   .txt: ITK-SNAP's label description ("IDX R G B A VIS MSH "LABEL"", A an opacity in
//        [0, 1]); FreeSurfer's LUT ("value name R G B A", A a transparency: 0 is opaque);
//        Slicer's .txt colour table (the same columns, A an alpha: 255 is opaque), told
//        from FreeSurfer's by its header or else by its alphas; or MRIcron's names
//        ("value name ..."), colours then from the .lut beside it or the palette.
//   .seg.nrrd: 3D Slicer's segmentation, the table in its own header (SegmentN_Name,
//        _Color, _LabelValue, _Layer; the segments of `segmentationLayer`);
// Errors name the file and line.
LabelTable readLabelTable(const std::string& path, int segmentationLayer = 0);
// A 3D Slicer segmentation (.seg.nrrd): a label map that carries its own table.
bool isSegmentation(const std::string& path);
// A segmentation's layers (the components of its 4D NRRD; segments of different layers may
// overlap), each with its segments' label values, sorted, from its header
// (core/segmentation.cpp, as the next).
std::vector<std::vector<int>> segmentationLayers(const std::string& path);
// The table of one layer's segments (readLabelTable's reading of a .seg.nrrd).
LabelTable readSegmentationTable(const std::string& path, int layer);
// The Caret XML label table (<Label Key="1" Red=".." Green=".." Blue=".." Alpha="..">
// <![CDATA[name]]></Label>) a NIfTI extension holds; `source` names the file in errors.
LabelTable parseCaretLabelTable(const std::string& xml, const std::string& source);
// The table a label volume carries itself, if any: a .seg.nrrd's header, a NIfTI's Caret
// extension (Volume::labelTableText); empty entries where none.
LabelTable labelTableOf(const std::string& path, const Volume& volume);

// A fixed palette of distinct colours, by label value (value 0 black): golden-angle hues
// at two lightnesses, so that neighbouring values differ.
glm::dvec3 paletteColor(int value);

// The label values a volume holds, sorted, with their voxel counts. Throws unless every
// finite voxel is an integer in [0, kMaxLabelValue] (`source` names the file).
std::vector<std::pair<int, std::size_t>> labelCounts(const Volume& volume,
                                                     const std::string& source);

}  // namespace volray
