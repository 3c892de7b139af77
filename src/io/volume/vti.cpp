// VTK XML image data (.vti).
#include <vtkImageData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "io/volume/formats.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace fs = std::filesystem;

namespace volray {

Volume readVti(const std::string& path, const VolumeLoadOptions& options) {
  std::string head = readPrefix(path, 4096);
  if (head.find("<VTKFile") == std::string::npos)
    throw Error(path, "not a VTK XML file (no <VTKFile> element)");
  if (head.find("type=\"ImageData\"") == std::string::npos)
    throw Error(path, "not a VTK XML image (.vti files hold ImageData)");
  auto at = head.find("WholeExtent=\"");
  if (at == std::string::npos) throw Error(path, "no WholeExtent in the ImageData element");
  std::istringstream ext(head.substr(at + 13));
  std::int64_t e[6];
  for (auto& x : e)
    if (!(ext >> x)) throw Error(path, "WholeExtent is not six integers");
  checkVoxelCount(path, e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1);
  // One piece covering the whole extent: VTK leaves the voxels outside a smaller piece
  // uninitialised.
  auto piece = head.find("<Piece", at);
  if (piece != std::string::npos) {
    auto pe = head.find("Extent=\"", piece);
    std::istringstream pext(pe == std::string::npos ? "" : head.substr(pe + 8));
    for (std::int64_t x : e) {
      std::int64_t y = 0;
      if (!(pext >> y) || y != x)
        throw Error(path,
                    "its Piece extent is not its WholeExtent (pieces that do not cover the "
                    "whole image are not supported)");
    }
  }

  vtkNew<vtkXMLImageDataReader> reader;
  Conversion conv;
  conv.component = options.component;
  return readWith(path, reader.Get(), conv);
}

bool writeVti(const std::string& file, const Volume& v) {
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(toImageData(v, true));
  w->SetFileName(file.c_str());
  return w->Write() == 1;
}

}  // namespace volray
