// A log-log scatter plot written with OpenImageIO (text through its FreeType renderer and
// the DejaVu fonts): the speed/accuracy plot of `volray bench`.
#pragma once

#include <string>
#include <vector>

#include "core/file_write.hpp"

namespace volray {

struct PlotPoint {
  double x, y;        // both > 0 (log axes)
  int series;         // index into PlotSpec::series (colour)
  std::string label;  // drawn beside the point
  bool front;         // on the Pareto front: ringed and joined by a line
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  std::vector<std::string> series;
  int width = 900, height = 600;
};

// Written as writeImage writes (read back before it takes its place; `alongside` there).
void writeScatterPlot(const std::string& path, const PlotSpec& spec,
                      const std::vector<PlotPoint>& points, const Alongside& alongside = {});

}  // namespace volray
