// The bridge between VTK's readers and core::Volume, shared by every format: VTK's console
// output silenced, its error and warning events turned into exceptions, and vtkImageData
// converted to and from a Volume. Included only by src/io/volume/*.cpp.
#pragma once

#include <vtkCallbackCommand.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <optional>
#include <string>

#include "core/volume.hpp"
#include "io/volume_reader.hpp"

class vtkImageData;
class vtkObject;

namespace volray {

// VTK prints what its objects report to a console window of its own; volray reports
// through errors and Volume::warnings instead (the traps still see every event). Once.
void quietVtk();

// Turns VTK's error and warning events into an exception: VTK readers report a truncated
// or corrupt file through its output window and then return garbage.
class VtkErrorTrap {
 public:
  // `warningsToo`: a warning is an error as well (what most readers say of a cut file).
  explicit VtkErrorTrap(vtkObject* object, bool warningsToo = true);
  // Throws Error(path, "the VTK reader reported: ...") if an event came.
  void check(const std::string& path) const;

 private:
  vtkNew<vtkCallbackCommand> callback_;
  std::string message_;
};

// How the reader's image becomes a Volume.
struct Conversion {
  double slope = 1, intercept = 0;  // data units = stored * slope + intercept
  ComponentChoice component;        // of a multi-component file
  // A 4D file read with its time points as components: `frames` blocks of equal size, the
  // component chosen within block `frame`.
  int frames = 1, frame = 0;
  // The grid the file's header describes, when a reader may have taken its first axis for
  // vector components (vtkNrrdReader does for a first size up to ~9): the values are the
  // same, x fastest, and are taken as scalars on this grid.
  std::optional<glm::ivec3> headerDims;
};

// The image as a Volume (not finalized: the caller sets the geometry the file states and
// readVolume finalizes once).
Volume fromImageData(const std::string& path, vtkImageData* image, const Conversion& conv = {});

// Runs a VTK reader on `path` with its errors trapped, and converts its output.
template <class Reader>
Volume readWith(const std::string& path, Reader* reader, const Conversion& conv) {
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  trap.check(path);
  return fromImageData(path, reader->GetOutput(), conv);
}

// A one-component image of the volume's values in its storedType; origin and direction
// only `withGeometry` (writers that take the geometry another way).
vtkSmartPointer<vtkImageData> toImageData(const Volume& v, bool withGeometry);
// VTK's type constant for a scalar type (the one table: kVtkTypes in the .cpp).
int vtkTypeOf(ScalarType t);

}  // namespace volray
