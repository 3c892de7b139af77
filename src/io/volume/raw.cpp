// Headerless raw voxels with a layout given on the command line: the file's length must
// equal what the layout needs.
#include <vtkImageData.h>
#include <vtkImageReader.h>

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

Volume readRaw(const std::string& path, const RawLayout& raw) {
  std::size_t bytes = bytesPerValue(raw.type);
  checkVoxelCount(path, raw.dims.x, raw.dims.y, raw.dims.z, vtkLoadBytesPerVoxel(bytes));
  int vtkType = vtkTypeOf(raw.type);
  std::uint64_t need =
      std::uint64_t(raw.dims.x) * raw.dims.y * raw.dims.z * bytes + raw.headerBytes;
  std::uint64_t have = fs::file_size(path);
  if (have != need) {
    std::ostringstream s;
    s << "holds " << have << " bytes; " << raw.dims.x << " x " << raw.dims.y << " x " << raw.dims.z
      << " " << toString(raw.type) << " voxels" << (raw.headerBytes ? " after the header" : "")
      << " need " << need;
    throw Error(path, s.str());
  }
  vtkNew<vtkImageReader> reader;
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.c_str());
  reader->SetFileDimensionality(3);
  reader->SetDataScalarType(vtkType);
  reader->SetNumberOfScalarComponents(1);
  reader->SetDataExtent(0, raw.dims.x - 1, 0, raw.dims.y - 1, 0, raw.dims.z - 1);
  reader->SetDataSpacing(raw.spacing.x, raw.spacing.y, raw.spacing.z);
  reader->SetHeaderSize(raw.headerBytes);
  reader->FileLowerLeftOn();  // x fastest from the first row: no image-style row flip
  if (raw.bigEndian)
    reader->SetDataByteOrderToBigEndian();
  else
    reader->SetDataByteOrderToLittleEndian();
  reader->Update();
  trap.check(path);
  return fromImageData(path, reader->GetOutput());
}

}  // namespace volray
