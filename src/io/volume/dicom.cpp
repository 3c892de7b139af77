// DICOM series through vtk-dicom: a folder (one series, or --series UID) or one file of it;
// slices sorted by position, the rescale applied, the patient matrix applied (LPS), gaps and
// uneven spacing reported as warnings. Also the series list for `volray info` and the
// writer the tests use.
#include <vtkDICOMCTGenerator.h>
#include <vtkDICOMDictHash.h>
#include <vtkDICOMDirectory.h>
#include <vtkDICOMMetaData.h>
#include <vtkDICOMReader.h>
#include <vtkDICOMUIDGenerator.h>
#include <vtkDICOMValue.h>
#include <vtkDICOMWriter.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/quiet_stderr.hpp"
#include "io/volume/dicom_objects.hpp"
#include "io/volume/formats.hpp"
#include "io/volume/guards.hpp"
#include "io/volume/vtk_bridge.hpp"

namespace fs = std::filesystem;

namespace volray {

bool hasDicomMagic(const std::string& path) {
  std::string head = readPrefix(path, 132);
  return head.size() == 132 && head.compare(128, 4, "DICM") == 0;
}

namespace {

// Why a file with the DICOM magic is in no series: what vtk-dicom could not read.
std::string unreadableReason(const std::string& file) {
  std::string ts = transferSyntaxOf(file);
  return "a DICOM file vtk-dicom could not read (transfer syntax " + transferSyntaxName(ts) +
         (ts == "1.2.840.10008.1.2.1.99" ? ", which it does not decode" : "; corrupt?") + ")";
}

struct ScannedFolder {
  vtkNew<vtkDICOMDirectory> directory;
  std::vector<std::string> unreadable;  // files with the DICOM magic in no series
  // A file the scan cannot parse (cut short, a bad item length) is an error naming it when
  // `strict` (a folder is read: the directory would leave it out and the series would load
  // with a gap); otherwise it is listed in `unreadable`.
  explicit ScannedFolder(const std::string& folder, bool strict = true) {
    quietVtk();
    VtkErrorTrap trap(directory);
    directory->SetDirectoryName(folder.c_str());
    directory->SetScanDepth(1);
    directory->RequirePixelDataOn();
    directory->Update();
    trap.check(folder);
    // A file with the DICOM magic that is in no series was not understood: refused, not
    // left out of the series with a gap where its slice was.
    std::set<std::string> seen;
    for (int s = 0; s < directory->GetNumberOfSeries(); ++s) {
      vtkStringArray* names = directory->GetFileNamesForSeries(s);
      for (vtkIdType n = 0; n < names->GetNumberOfValues(); ++n)
        seen.insert(fs::path(std::string(names->GetValue(n))).lexically_normal().string());
    }
    std::error_code ec;
    int listed = 0;
    for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
      if (++listed > 100000) break;  // a bound on the listing
      std::string name = it->path().lexically_normal().string();
      if (it->is_regular_file(ec) && !seen.count(name) && hasDicomMagic(name)) {
        if (strict) throw Error(name, unreadableReason(name) + ", in the folder being read");
        unreadable.push_back(name);
      }
    }
  }
  std::string uid(int s) {
    return directory->GetMetaDataForSeries(s)->Get(DC::SeriesInstanceUID).AsString();
  }
};

// The one warning for the strangers of a file's folder that could not be read.
std::string leftOut(const std::vector<std::string>& unreadable) {
  std::string names;
  for (std::size_t k = 0; k < unreadable.size() && k < 3; ++k)
    names += (k ? ", " : "") + fs::path(unreadable[k]).filename().string();
  if (unreadable.size() > 3) names += ", ...";
  return std::to_string(unreadable.size()) +
         " other DICOM file(s) of its folder could not be read and were left out (" + names +
         "; `volray info` on one says why)";
}

DicomSeries describe(ScannedFolder& scan, int s) {
  vtkDICOMMetaData* meta = scan.directory->GetMetaDataForSeries(s);
  return {scan.uid(s), meta->Get(DC::Modality).AsString(),
          meta->Get(DC::SeriesDescription).AsString(),
          int(scan.directory->GetFileNamesForSeries(s)->GetNumberOfValues())};
}

// vtk-dicom's reader sorts slices by ImagePositionPatient along the slice normal and takes
// the spacing from the positions; it keeps a uniform grid across a missing slice, so the
// spacings are checked here and a gap or an uneven spacing becomes a warning with numbers.
void checkSliceSpacing(const std::string& path, vtkDICOMReader* reader, Volume& v) {
  vtkDICOMMetaData* meta = reader->GetMetaData();
  vtkIntArray* files = reader->GetFileIndexArray();
  if (!meta || !files || files->GetNumberOfTuples() < 3) return;
  const vtkDICOMValue& iop = meta->Get(0, DC::ImageOrientationPatient);
  if (iop.GetNumberOfValues() < 6) return;
  glm::dvec3 row(iop.GetDouble(0), iop.GetDouble(1), iop.GetDouble(2));
  glm::dvec3 col(iop.GetDouble(3), iop.GetDouble(4), iop.GetDouble(5));
  glm::dvec3 normal = glm::normalize(glm::cross(row, col));
  std::vector<double> positions;
  for (vtkIdType k = 0; k < files->GetNumberOfTuples(); ++k) {
    const vtkDICOMValue& ipp = meta->Get(int(files->GetComponent(k, 0)), DC::ImagePositionPatient);
    if (ipp.GetNumberOfValues() < 3) return;
    positions.push_back(
        glm::dot(normal, glm::dvec3(ipp.GetDouble(0), ipp.GetDouble(1), ipp.GetDouble(2))));
  }
  std::vector<double> gaps;
  for (std::size_t k = 1; k < positions.size(); ++k)
    gaps.push_back(std::abs(positions[k] - positions[k - 1]));
  std::vector<double> sorted = gaps;
  std::sort(sorted.begin(), sorted.end());
  double typical = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    if (std::abs(gaps[k] - typical) > 0.01 * typical + 1e-6) {
      std::ostringstream s;
      s.precision(4);
      s << path << ": slices " << k << " and " << k + 1 << " are " << gaps[k]
        << " mm apart where the series' "
        << "spacing is " << typical << " mm ("
        << (gaps[k] > typical ? "a gap: a missing slice?" : "uneven spacing") << "); the grid uses "
        << v.spacing.z << " mm throughout";
      v.warnings.push_back(s.str());
    }
  }
}

}  // namespace

Volume readDicom(const std::string& path, const VolumeLoadOptions& options) {
  bool isFolder = fs::is_directory(path);
  std::string folder = isFolder ? path : fs::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  // Given one file, its own series is read: a stranger in its folder that cannot be read
  // is left out with a warning; the file itself unreadable is the error.
  ScannedFolder scan(folder, isFolder);
  for (const std::string& bad : scan.unreadable)
    if (std::error_code e; fs::equivalent(bad, path, e)) throw Error(path, unreadableReason(path));
  int n = scan.directory->GetNumberOfSeries();
  if (n == 0) throw Error(path, "no DICOM series with pixel data in " + folder);
  int chosen = -1;
  for (int s = 0; s < n && chosen < 0; ++s) {
    if (!options.series.empty()) {
      if (scan.uid(s) == options.series) chosen = s;
    } else if (!isFolder) {
      vtkStringArray* names = scan.directory->GetFileNamesForSeries(s);
      for (vtkIdType k = 0; k < names->GetNumberOfValues(); ++k)
        if (std::error_code e;
            fs::equivalent(fs::path(std::string(names->GetValue(k))), fs::path(path), e))
          chosen = s;
    } else if (n == 1) {
      chosen = 0;
    }
  }
  if (chosen < 0) {
    std::string list;
    for (int s = 0; s < n; ++s) {
      DicomSeries d = describe(scan, s);
      list += (s ? "; " : "") + d.uid + " (" + d.modality + ", " + std::to_string(d.files) +
              " files" + (d.description.empty() ? "" : ", \"" + d.description + "\"") + ")";
    }
    throw Error(path,
                (options.series.empty()
                     ? "holds " + std::to_string(n) + " series: choose one with --series UID: "
                     : "has no series " + options.series + "; it holds: ") +
                    list);
  }
  vtkNew<vtkDICOMReader> reader;
  VtkErrorTrap trap(reader);
  reader->SetFileNames(scan.directory->GetFileNamesForSeries(chosen));
  reader->SetMemoryRowOrderToFileNative();  // rows as stored; the patient matrix places them
  reader->AutoRescaleOn();                  // RescaleSlope / RescaleIntercept applied (CT in HU)
  reader->UpdateInformation();              // the files' meta data, before any pixel is read
  trap.check(path);
  refuseMosaic(path, reader->GetMetaData());
  {
    // GDCM's JPEG 2000 codec prints "Warning: In .../gdcmBitmap.cxx ..." to stderr on
    // streams it decodes fine (gdcmconv --j2k output); errors still reach the trap.
    QuietStderr quiet;
    reader->Update();
  }
  trap.check(path);
  Conversion conv;
  conv.component = options.component;
  Volume v = fromImageData(path, reader->GetOutput(), conv);
  // vtkDICOMReader's output is right only with its PatientMatrix applied (LPS).
  if (vtkMatrix4x4* m = reader->GetPatientMatrix()) {
    glm::dmat3 dir;
    for (int c = 0; c < 3; ++c)
      dir[c] = glm::dvec3(m->GetElement(0, c), m->GetElement(1, c), m->GetElement(2, c));
    glm::dvec3 t(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3));
    v.origin = dir * v.origin + t;
    v.direction = dir * v.direction;
  }
  // An RT Dose's frames are slices at its GridFrameOffsetVector: vtk-dicom gives them as
  // the components of one slice.
  if (framesAreOffsets(reader->GetMetaData()))
    v = stackFrames(path, reader->GetOutput(), reader->GetMetaData(), v);
  checkSliceSpacing(path, reader, v);
  if (!scan.unreadable.empty()) v.warnings.push_back(leftOut(scan.unreadable));
  // CT values after the rescale are Hounsfield units (PS3.3 C.11.1.1.2: a CT's
  // RescaleType is HU when absent); what the colour bar calls them.
  if (describe(scan, chosen).modality == "CT") v.units = "HU";
  return v;
}

std::vector<DicomSeries> listDicomSeries(const std::string& folder) {
  ScannedFolder scan(folder);
  std::vector<DicomSeries> out;
  for (int s = 0; s < scan.directory->GetNumberOfSeries(); ++s) out.push_back(describe(scan, s));
  return out;
}

std::string writeDicomSeries(const std::string& folder, const std::string& prefix, const Volume& v,
                             double rescaleSlope, double rescaleIntercept) {
  vtkNew<vtkDICOMCTGenerator> generator;
  vtkNew<vtkDICOMMetaData> meta;
  std::string uid = vtkDICOMUIDGenerator::GetDefault()->GenerateUID(DC::SeriesInstanceUID);
  meta->Set(DC::SeriesInstanceUID, uid);
  meta->Set(DC::SeriesDescription, prefix);
  // Stored integers, as a scanner writes them: stored = (value - intercept) / slope.
  Volume stored = v;
  stored.storedType = ScalarType::u16;
  for (float& x : stored.editValues()) {
    double s = std::round((x - rescaleIntercept) / rescaleSlope);
    if (s < 0 || s > 65535) throw Error(folder, "a value does not fit 16 bits with this rescale");
    x = float(s);
  }
  vtkSmartPointer<vtkImageData> image = toImageData(stored, false);
  vtkNew<vtkMatrix4x4> m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, v.direction[c][r]);
    m->SetElement(r, 3, v.origin[r]);
  }
  vtkNew<vtkDICOMWriter> writer;
  VtkErrorTrap trap(writer), generatorTrap(generator);
  writer->SetInputData(image);
  writer->SetGenerator(generator);
  writer->SetMetaData(meta);
  writer->SetPatientMatrix(m);
  writer->SetMemoryRowOrderToFileNative();
  writer->SetRescaleSlope(rescaleSlope);
  writer->SetRescaleIntercept(rescaleIntercept);
  writer->SetFilePrefix(folder.c_str());
  writer->SetFilePattern(("%s/" + prefix + "%04d.dcm").c_str());
  writer->Write();
  generatorTrap.check(folder);
  trap.check(folder);
  // The generator makes its own SeriesInstanceUID: find the series by its description.
  for (const DicomSeries& s : listDicomSeries(folder))
    if (s.description == prefix) return s.uid;
  throw Error(folder, "the written series is not found");
}

}  // namespace volray
