#include "io/volume/vtk_bridge.hpp"

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkLogger.h>
#include <vtkMatrix3x3.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <mutex>
#include <sstream>
#include <type_traits>

#include "core/error.hpp"
#include "io/volume/guards.hpp"

namespace volray {

namespace {

class QuietOutputWindow : public vtkOutputWindow {
 public:
  static QuietOutputWindow* New();
  vtkTypeMacro(QuietOutputWindow, vtkOutputWindow) void DisplayText(const char*) override {}
};
vtkStandardNewMacro(QuietOutputWindow);

// VTK's scalar types and volray's, the one table both directions read (VTK_CHAR is read
// as signed).
struct VtkType {
  int vtk;
  ScalarType type;
};
constexpr VtkType kVtkTypes[] = {
    {VTK_UNSIGNED_CHAR, ScalarType::u8},   {VTK_SIGNED_CHAR, ScalarType::i8},
    {VTK_UNSIGNED_SHORT, ScalarType::u16}, {VTK_SHORT, ScalarType::i16},
    {VTK_UNSIGNED_INT, ScalarType::u32},   {VTK_INT, ScalarType::i32},
    {VTK_FLOAT, ScalarType::f32},          {VTK_DOUBLE, ScalarType::f64}};

// Integer voxels whose rescaled values are integers within Volume::kCodeSpan steps go to
// codes directly, so that a 16-bit file is never held as floats (the memory bound at scale);
// anything else to floats.
template <class T>
void copyValues(const T* src, std::size_t n, int stride, int offset, double slope, double intercept,
                Volume& dst) {
  auto at = [&](std::size_t k) { return double(src[k * stride + offset]) * slope + intercept; };
  if constexpr (std::is_integral_v<T>) {
    if (slope == std::floor(slope) && intercept == std::floor(intercept) && n > 0) {
      T lo = src[offset], hi = lo;
      if (stride == 1) {
        for (const T* x = src + offset; x != src + offset + n; ++x)  // vectorised
          lo = std::min(lo, *x), hi = std::max(hi, *x);
      } else {
        for (std::size_t k = 0; k < n; ++k) {
          lo = std::min(lo, src[k * stride + offset]);
          hi = std::max(hi, src[k * stride + offset]);
        }
      }
      double a = double(lo) * slope + intercept, b = double(hi) * slope + intercept;
      double origin = std::min(a, b);
      if (std::abs(b - a) <= Volume::kCodeSpan && std::max(std::abs(a), std::abs(b)) <= 16777216) {
        dst.codeOrigin = origin;
        dst.codes.resize(n);
        if (slope == 1)  // the usual case, in integers: code = stored - smallest stored
          for (std::size_t k = 0; k < n; ++k)
            dst.codes[k] = std::uint16_t(std::int64_t(src[k * stride + offset]) - lo);
        else
          for (std::size_t k = 0; k < n; ++k) dst.codes[k] = std::uint16_t(at(k) - origin);
        return;
      }
    }
  }
  std::vector<float>& floats = dst.values.held();
  floats.resize(n);
  for (std::size_t k = 0; k < n; ++k) floats[k] = float(at(k));
}

// The Euclidean length of `count` rescaled components from `offset` of every tuple.
template <class T>
void copyMagnitudes(const T* src, std::size_t n, int stride, int offset, int count, double slope,
                    double intercept, std::vector<float>& dst) {
  dst.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    double sum = 0;
    for (int c = 0; c < count; ++c) {
      double x = double(src[k * stride + offset + c]) * slope + intercept;
      sum += x * x;
    }
    dst[k] = float(std::sqrt(sum));
  }
}

}  // namespace

void quietVtk() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkNew<QuietOutputWindow> quiet;
    vtkOutputWindow::SetInstance(quiet);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);  // VTK 9 also logs to stderr
  });
}

VtkErrorTrap::VtkErrorTrap(vtkObject* object, bool warningsToo) {
  callback_->SetClientData(this);
  callback_->SetCallback([](vtkObject*, unsigned long, void* self, void* text) {
    auto* trap = static_cast<VtkErrorTrap*>(self);
    if (trap->message_.empty() && text) trap->message_ = static_cast<const char*>(text);
  });
  object->AddObserver(vtkCommand::ErrorEvent, callback_);
  if (warningsToo) object->AddObserver(vtkCommand::WarningEvent, callback_);
}

void VtkErrorTrap::check(const std::string& path) const {
  if (message_.empty()) return;
  std::string m = message_;
  // VTK's messages start with "ERROR: In file.cxx, line N\nvtkReader (0x..): text", and
  // a message passed on by another object holds one of those in turn.
  for (int depth = 0;
       depth < 4 && (m.rfind("ERROR: In ", 0) == 0 || m.rfind("Warning: In ", 0) == 0); ++depth)
    if (auto p = m.find("): "); p != std::string::npos) m = m.substr(p + 3);
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  while (!m.empty() && std::isspace(static_cast<unsigned char>(m.back()))) m.pop_back();
  throw Error(path, "the VTK reader reported: " + m);
}

Volume fromImageData(const std::string& path, vtkImageData* image, const Conversion& conv) {
  if (!image) throw Error(path, "the reader produced no image");
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars) throw Error(path, "the file holds no point scalars");
  Volume v;
  int d[3];
  image->GetDimensions(d);
  v.dims = {d[0], d[1], d[2]};
  double s[3], o[3];
  image->GetSpacing(s);
  image->GetOrigin(o);
  v.spacing = {s[0], s[1], s[2]};
  v.origin = {o[0], o[1], o[2]};
  vtkMatrix3x3* m = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.direction[c][r] = m->GetElement(r, c);
  int comps = scalars->GetNumberOfComponents();
  if (conv.frames < 1 || comps % conv.frames != 0 || conv.frame < 0 || conv.frame >= conv.frames)
    throw Error(path, "the reader's components do not match the file's time points");
  const int perFrame = comps / conv.frames;  // components of one time point
  const ComponentChoice& choice = conv.component;
  int stride = comps, offset = conv.frame * perFrame + choice.index, count = 1;
  if (choice.magnitude) offset = conv.frame * perFrame, count = perFrame;
  if (conv.headerDims && *conv.headerDims != v.dims) {
    glm::ivec3 h = *conv.headerDims;
    if (std::size_t(scalars->GetNumberOfTuples()) * comps != std::size_t(h.x) * h.y * h.z)
      throw Error(path, "the reader's grid does not match the header's");
    v.dims = h;
    stride = 1;
    offset = 0;
    count = 1;
    v.components = 1;
    v.componentShown = 0;
  } else {
    chooseComponent(path, perFrame, choice, v);
  }
  std::size_t n = v.voxelCount();
  if (std::size_t(scalars->GetNumberOfTuples()) * comps / stride != n) {
    std::ostringstream e;
    e << "holds " << scalars->GetNumberOfTuples() << " values for " << n << " voxels";
    throw Error(path, e.str());
  }
  const void* p = scalars->GetVoidPointer(0);
  int type = scalars->GetDataType() == VTK_CHAR ? VTK_SIGNED_CHAR : scalars->GetDataType();
  const VtkType* t = std::find_if(std::begin(kVtkTypes), std::end(kVtkTypes),
                                  [&](const VtkType& k) { return k.vtk == type; });
  if (t == std::end(kVtkTypes))
    throw Error(path, std::string("unsupported scalar type ") + scalars->GetDataTypeAsString());
  v.storedType = t->type;
  switch (t->type) {
#define VOLRAY_CASE(STYPE, CTYPE)                                                                 \
  case ScalarType::STYPE:                                                                         \
    if (count > 1)                                                                                \
      copyMagnitudes(static_cast<const CTYPE*>(p), n, stride, offset, count, conv.slope,          \
                     conv.intercept, v.values.held());                                            \
    else                                                                                          \
      copyValues(static_cast<const CTYPE*>(p), n, stride, offset, conv.slope, conv.intercept, v); \
    break;
    VOLRAY_CASE(u8, unsigned char)
    VOLRAY_CASE(i8, signed char)
    VOLRAY_CASE(u16, unsigned short)
    VOLRAY_CASE(i16, short)
    VOLRAY_CASE(u32, unsigned int)
    VOLRAY_CASE(i32, int)
    VOLRAY_CASE(f32, float)
    VOLRAY_CASE(f64, double)
#undef VOLRAY_CASE
  }
  return v;
}

int vtkTypeOf(ScalarType t) {
  for (const VtkType& k : kVtkTypes)
    if (k.type == t) return k.vtk;
  return VTK_FLOAT;
}

vtkSmartPointer<vtkImageData> toImageData(const Volume& v, bool withGeometry) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(v.dims.x, v.dims.y, v.dims.z);
  image->SetSpacing(v.spacing.x, v.spacing.y, v.spacing.z);
  if (withGeometry) {
    image->SetOrigin(v.origin.x, v.origin.y, v.origin.z);
    double m[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[3 * r + c] = v.direction[c][r];
    image->SetDirectionMatrix(m);
  }
  image->AllocateScalars(vtkTypeOf(v.storedType), 1);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  for (std::size_t k = 0; k < v.storedCount(); ++k) a->SetComponent(vtkIdType(k), 0, v.value(k));
  return image;
}

}  // namespace volray
