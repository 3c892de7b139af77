// Class 2: what a header declares against what the file holds. Every reader compares the
// two and refuses the file, naming it; no voxel reaches the renderer that was not read.
// The kit's files are cut, or their headers patched to claim more (or other) than is there.
#include <cstdint>
#include <cstring>

#include "core/volume.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "robustness/robustness.hpp"

namespace volray::robustness {

namespace {

const Defect D = Defect::declaredSizes;

std::string le16(std::int16_t v) {
  return std::string(reinterpret_cast<const char*>(&v), 2);
}
std::string le32(std::int32_t v) {
  return std::string(reinterpret_cast<const char*>(&v), 4);
}
std::string lef(float v) {
  return std::string(reinterpret_cast<const char*>(&v), 4);
}

// The kit's .vti in another layout (raw: a UInt32 byte count, then the voxels).
void rawVti(const Kit& k, const std::string& name, bool compressed) {
  writeVtiWithLayout(k.file(name), kitVolume(), {false, compressed});
}
std::size_t appendedStart(const Kit& k, const std::string& name) {
  std::string bytes = k.read(name);
  return bytes.find('_', bytes.find("<AppendedData")) + 1;
}

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t k = 0; k < bytes.size(); k += 3) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[k])) << 16;
    if (k + 1 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[k + 1])) << 8;
    if (k + 2 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[k + 2]));
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += k + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
    out += k + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

// A 4 x 3 x 2 .vti of shorts whose one array is inline: `format` "binary" (base64 of the
// UInt32 byte count and the voxels) or "ascii"; `keep` of its content's characters kept.
std::string inlineVti(const std::string& format, double keep) {
  std::string voxelBytes;
  for (int n = 0; n < 24; ++n) voxelBytes += le16(std::int16_t(10 * n));
  std::string content;
  if (format == "binary") {
    content = base64(le32(48) + voxelBytes);
  } else {
    for (int n = 0; n < 24; ++n) content += std::to_string(10 * n) + " ";
  }
  if (keep < 1) content.resize(std::size_t(double(content.size()) * keep) / 4 * 4);
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
         "  <ImageData WholeExtent=\"0 3 0 2 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
         "    <Piece Extent=\"0 3 0 2 0 1\">\n      <PointData Scalars=\"v\">\n"
         "        <DataArray type=\"Int16\" Name=\"v\" format=\"" +
         format + "\">" + content +
         "</DataArray>\n      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
}

void sh(const Kit& k, const std::string& cmd) {
  if (std::system(("cd " + k.dir() + " && " + cmd).c_str()) != 0) std::abort();
}

// A NRRD header for the kit's 12 x 10 x 8 shorts, `extra` lines added.
std::string nrrdHeader(const std::string& sizes, const std::string& extra) {
  return "NRRD0004\ntype: short\ndimension: 3\nsizes: " + sizes +
         "\nencoding: raw\nendian: little\nspacings: 0.8 0.8 1.5\n" + extra + "\n";
}
std::string voxels(std::size_t count) {
  std::string s;
  for (std::size_t n = 0; n < count; ++n) s += le16(std::int16_t(n));
  return s;
}

}  // namespace

std::vector<Case> declaredSizeCases() {
  const std::string info = "volray info ", render = "volray render ";
  return {
      // .vti
      {"VtiCutInItsVoxels",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.truncate("p.vti", 1500); }},
      // Inline arrays cut short: VTK fills what they lack with zeros, without a word.
      {"VtiInlineBinaryCutToAQuarter",
       D,
       info + "i.vti",
       {"i.vti", "DataArray"},
       [](auto& k) { k.write("i.vti", inlineVti("binary", 0.25)); }},
      {"VtiInlineAsciiCutToAQuarter",
       D,
       info + "i.vti",
       {"i.vti", "DataArray"},
       [](auto& k) { k.write("i.vti", inlineVti("ascii", 0.25)); }},
      {"VtiInlineWhole",  // the same files whole read, so the refusals above are the cut's
       D,
       info + "b.vti && volray info a.vti",
       {},
       [](auto& k) {
         k.write("b.vti", inlineVti("binary", 1.0));
         k.write("a.vti", inlineVti("ascii", 1.0));
       },
       0},
      {"VtiCutInItsHeader",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.truncate("p.vti", 300); }},
      {"VtiWithoutItsAppendedData",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.truncate("p.vti", k.read("p.vti").find("<AppendedData")); }},
      {"VtiBlockClaimsMoreCompressedBytes",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", "AQAAAACAAACABwAA8AUAAA==", "AQAAAACAAACABwAADycAAA=="); }},
      {"VtiBlockClaimsMoreVoxelBytes",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", "AQAAAACAAACABwAA8AUAAA==", "AQAAAACAAACgDwAA8AUAAA=="); }},
      {"VtiClaimsTwoBlocks",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", "AQAAAACAAACABwAA8AUAAA==", "AgAAAACAAACABwAA8AUAAA=="); }},
      {"VtiRawCut",
       D,
       info + "r.vti",
       {"r.vti"},
       [](auto& k) {
         rawVti(k, "r.vti", false);
         k.truncate("r.vti", appendedStart(k, "r.vti") + 1000);
       }},
      {"VtiRawCountClaimsMore",
       D,
       info + "r.vti",
       {"r.vti"},
       [](auto& k) {
         rawVti(k, "r.vti", false);
         k.patch("r.vti", appendedStart(k, "r.vti"), le32(4000));
       }},
      {"VtiRawCountClaimsLess",
       D,
       info + "r.vti",
       {"r.vti"},
       [](auto& k) {
         rawVti(k, "r.vti", false);
         k.patch("r.vti", appendedStart(k, "r.vti"), le32(1000));
       }},
      {"VtiRawCompressedCut",
       D,
       info + "r.vti",
       {"r.vti"},
       [](auto& k) {
         rawVti(k, "r.vti", true);
         k.truncate("r.vti", appendedStart(k, "r.vti") + 200);
       }},
      {"VtiPieceSmallerThanItsWhole",
       D,
       info + "p.vti",
       {"p.vti", "Piece"},
       [](auto& k) {
         k.replace("p.vti", "<Piece Extent=\"0 11 0 9 0 7\"", "<Piece Extent=\"0 11 0 9 0 3\"");
       }},
      {"VtiExtentLargerThanItsData",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) {
         k.replace("p.vti", "WholeExtent=\"0 11 0 9 0 7\"", "WholeExtent=\"0 11 0 9 0 8\"");
         k.replace("p.vti", "<Piece Extent=\"0 11 0 9 0 7\"", "<Piece Extent=\"0 11 0 9 0 8\"");
       }},
      {"VtiDeclaresTwoComponents",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) {
         k.replace("p.vti", "Name=\"ImageScalars\"",
                   "Name=\"ImageScalars\" NumberOfComponents=\"2\"");
       }},
      {"VtiDeclaresDoubles",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", "type=\"Int16\"", "type=\"Float64\""); }},
      {"VtiOffsetPastItsData",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", "offset=\"0\"", "offset=\"99999\""); }},
      {"VtiHeaderTypeUInt64",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", "header_type=\"UInt32\"", "header_type=\"UInt64\""); }},
      {"VtiWithoutItsCompressor",
       D,
       info + "p.vti",
       {"p.vti"},
       [](auto& k) { k.replace("p.vti", " compressor=\"vtkZLibDataCompressor\"", ""); }},
      // NIfTI
      {"NiftiCutInItsVoxels",
       D,
       info + "p.nii",
       {"p.nii", "truncated"},
       [](auto& k) { k.truncate("p.nii", 2000); }},
      {"NiftiHeaderOnly", D, info + "p.nii", {"p.nii"}, [](auto& k) { k.truncate("p.nii", 352); }},
      {"NiftiCutInItsHeader",
       D,
       info + "p.nii",
       {"p.nii"},
       [](auto& k) { k.truncate("p.nii", 200); }},
      {"NiftiVoxOffsetPastItsEnd",
       D,
       info + "p.nii",
       {"p.nii"},
       [](auto& k) { k.patch("p.nii", 108, lef(100000)); }},
      {"NiftiDimLargerThanItsData",
       D,
       info + "p.nii",
       {"p.nii"},
       [](auto& k) { k.patch("p.nii", 46, le16(9)); }},
      {"NiftiBitpixNotItsDatatype",
       D,
       info + "p.nii",
       {"p.nii", "bitpix"},
       [](auto& k) { k.patch("p.nii", 72, le16(32)); }},
      {"NiftiUnknownDatatype",
       D,
       info + "p.nii",
       {"p.nii", "datatype"},
       [](auto& k) { k.patch("p.nii", 70, le16(1234)); }},
      {"NiftiSizeofHdrWrong",
       D,
       info + "p.nii",
       {"p.nii"},
       [](auto& k) { k.patch("p.nii", 0, le32(123)); }},
      {"NiftiMoreDimensionsThanSeven",
       D,
       info + "p.nii",
       {"p.nii"},
       [](auto& k) { k.patch("p.nii", 40, le16(9)); }},
      {"NiftiFourDimensionalWithTooFewFrames",
       D,
       info + "p.nii",
       {"p.nii"},
       [](auto& k) {
         k.patch("p.nii", 40, le16(4));
         k.patch("p.nii", 48, le16(3));
       }},
      {"NiftiGzipOfACutFile",
       D,
       info + "c.nii.gz",
       {"c.nii.gz"},
       [](auto& k) { k.write("c.nii.gz", k.gzipped(k.read("p.nii").substr(0, 2000))); }},
      {"NiftiGzipStreamCut",
       D,
       info + "c.nii.gz",
       {"c.nii.gz"},
       [](auto& k) { k.write("c.nii.gz", k.gzipped(k.read("p.nii")).substr(0, 300)); }},
      {"AnalyzeImageShorterThanItsHeader",
       D,
       info + "a.hdr",
       {"a"},
       [](auto& k) {
         std::string all = k.read("p.nii");
         std::string header = all.substr(0, 348);
         header.replace(344, 4, std::string(4, '\0'));  // no magic: Analyze 7.5
         k.write("a.hdr", header);
         k.write("a.img", all.substr(352, 1000));
       }},
      {"NiftiPairWithoutItsImage",
       D,
       info + "n.hdr",
       {"n.img"},
       [](auto& k) {
         std::string header = k.read("p.nii").substr(0, 348);
         header.replace(344, 4, std::string("ni1\0", 4));
         k.write("n.hdr", header);
       }},
      // MetaImage
      {"MetaImageCut",
       D,
       info + "p.mha",
       {"p.mha", "truncated"},
       [](auto& k) { k.truncate("p.mha", 1500); }},
      {"MetaImageDimSizeLarger",
       D,
       info + "p.mha",
       {"p.mha"},
       [](auto& k) { k.replace("p.mha", "DimSize = 12 10 8", "DimSize = 12 10 9"); }},
      {"MetaImageUnknownElementType",
       D,
       info + "p.mha",
       {"p.mha"},
       [](auto& k) { k.replace("p.mha", "MET_SHORT", "MET_QUATERNION"); }},
      {"MetaImageTwoDimensions",
       D,
       info + "p.mha",
       {"p.mha"},
       [](auto& k) { k.replace("p.mha", "NDims = 3", "NDims = 2"); }},
      {"MetaImageClaimsCompressedData",
       D,
       info + "p.mha",
       {"p.mha"},
       [](auto& k) { k.replace("p.mha", "CompressedData = False", "CompressedData = True"); }},
      {"MetaImageCompressedSizeWrong",
       D,
       info + "z.mha",
       {"z.mha"},
       [](auto& k) {
         std::string text = k.read("p.mha");
         std::string header = text.substr(0, text.find("ElementDataFile"));
         k.write("z.mha", header.replace(header.find("CompressedData = False"), 22,
                                         "CompressedData = True\nCompressedDataSize = 5000") +
                              "ElementDataFile = LOCAL\n" + std::string(300, 'x'));
       }},
      {"MetaImageThreeChannelsDeclared",
       D,
       info + "p.mha",
       {"p.mha"},
       [](auto& k) {
         k.replace("p.mha", "ElementType", "ElementNumberOfChannels = 3\nElementType");
       }},
      {"MetaImageDataFileMissing",
       D,
       info + "d.mhd",
       {"gone.raw"},
       [](auto& k) {
         std::string text = k.read("p.mha");
         k.write("d.mhd",
                 text.substr(0, text.find("ElementDataFile")) + "ElementDataFile = gone.raw\n");
       }},
      {"MetaImageDataFileShort",
       D,
       info + "d.mhd",
       {"d"},
       [](auto& k) {
         std::string text = k.read("p.mha");
         k.write("d.mhd",
                 text.substr(0, text.find("ElementDataFile")) + "ElementDataFile = d.raw\n");
         k.write("d.raw", voxels(100));
       }},
      // Legacy .vtk
      {"LegacyVtkCut", D, info + "p.vtk", {"p.vtk"}, [](auto& k) { k.truncate("p.vtk", 1000); }},
      {"LegacyVtkDimensionsLarger",
       D,
       info + "p.vtk",
       {"p.vtk"},
       [](auto& k) { k.replace("p.vtk", "DIMENSIONS 12 10 8", "DIMENSIONS 12 10 9"); }},
      {"LegacyVtkPointDataNotItsGrid",
       D,
       info + "p.vtk",
       {"p.vtk"},
       [](auto& k) { k.replace("p.vtk", "POINT_DATA 960", "POINT_DATA 961"); }},
      {"LegacyVtkAsciiTooFewValues",
       D,
       info + "a.vtk",
       {"a.vtk"},
       [](auto& k) {
         k.write(
             "a.vtk",
             "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
             "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS v float 1\nLOOKUP_TABLE "
             "default\n1 2 3 4 5 6 7\n");
       }},
      {"LegacyVtkAsciiText",
       D,
       info + "a.vtk",
       {"a.vtk"},
       [](auto& k) {
         k.write(
             "a.vtk",
             "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
             "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS v float 1\nLOOKUP_TABLE "
             "default\n1 2 3 four 5 6 7 8\n");
       }},
      {"LegacyVtkUnknownType",
       D,
       info + "p.vtk",
       {"p.vtk"},
       [](auto& k) {
         k.replace("p.vtk", "SCALARS ImageScalars short", "SCALARS ImageScalars quaternion");
       }},
      // NRRD
      {"NrrdCut",
       D,
       info + "c.nrrd",
       {"c.nrrd", "truncated"},
       [](auto& k) { k.write("c.nrrd", nrrdHeader("12 10 8", "") + voxels(900)); }},
      {"NrrdDetachedDataShort",
       D,
       info + "d.nhdr",
       {"d"},
       [](auto& k) {
         k.write("d.nhdr", nrrdHeader("12 10 8", "data file: d.raw"));
         k.write("d.raw", voxels(500));
       }},
      {"NrrdDetachedDataMissing",
       D,
       info + "d.nhdr",
       {"gone.raw"},
       [](auto& k) { k.write("d.nhdr", nrrdHeader("12 10 8", "data file: gone.raw")); }},
      {"NrrdGzipCut",
       D,
       info + "g.nrrd",
       {"g.nrrd"},
       [](auto& k) {
         std::string gz = k.gzipped(voxels(960));
         k.write("g.nrrd",
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: 12 10 8\nencoding: gzip\n"
                 "endian: little\n\n" +
                     gz.substr(0, gz.size() / 2));
       }},
      {"NrrdFourSizesForThreeDimensions",
       D,
       info + "c.nrrd",
       {"c.nrrd"},
       [](auto& k) { k.write("c.nrrd", nrrdHeader("12 10 8 2", "") + voxels(960)); }},
      // 4D NRRD (volray streams these voxels: a Slicer segmentation's layers, vectors)
      {"Nrrd4dCut",
       D,
       info + "c.nrrd",
       {"c.nrrd", "truncated"},
       [](auto& k) {
         k.write("c.nrrd",
                 "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 12 10 8\nencoding: raw\n"
                 "endian: little\nkinds: list domain domain domain\n\n" +
                     voxels(1900));
       }},
      {"Nrrd4dGzipCut",
       D,
       info + "g.nrrd --component 1",
       {"g.nrrd", "gzip"},
       [](auto& k) {
         std::string gz = k.gzipped(voxels(1920));
         k.write("g.nrrd",
                 "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 12 10 8\nencoding: gzip\n"
                 "endian: little\nkinds: list domain domain domain\n\n" +
                     gz.substr(0, gz.size() - 8));
       }},
      {"Nrrd4dComponentPastTheList",
       D,
       info + "c.nrrd --component 2",
       {"c.nrrd", "component 2"},
       [](auto& k) {
         k.write("c.nrrd",
                 "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 12 10 8\nencoding: raw\n"
                 "endian: little\nkinds: list domain domain domain\n\n" +
                     voxels(1920));
       }},
      {"Nrrd4dHugeList",
       D,
       info + "c.nrrd",
       {"c.nrrd", "65536"},
       [](auto& k) {
         k.write("c.nrrd",
                 "NRRD0004\ntype: short\ndimension: 4\nsizes: 99999999 12 10 8\n"
                 "encoding: raw\nendian: little\nkinds: list domain domain domain\n\n" +
                     voxels(1920));
       }},
      // Raw files given a layout
      {"RawShorterThanItsDims",
       D,
       info + "v.raw --raw-dims 12,10,8 --raw-type i16",
       {"v.raw"},
       [](auto& k) { k.write("v.raw", voxels(959)); }},
      {"RawLongerThanItsDims",
       D,
       info + "v.raw --raw-dims 12,10,8 --raw-type i16",
       {"v.raw"},
       [](auto& k) { k.write("v.raw", voxels(961)); }},
      {"RawOddByteCount",
       D,
       info + "v.raw --raw-dims 12,10,8 --raw-type i16",
       {"v.raw"},
       [](auto& k) { k.write("v.raw", voxels(960) + "x"); }},
      // DICOM
      {"DicomSliceCut",
       D,
       info + "dcm",
       {"dcm"},
       [](auto& k) {
         sh(k, "mkdir dcm");
         writeDicomSeries(k.file("dcm"), "s", kitVolume(), 1, -2048);
         k.truncate("dcm/s0003.dcm", k.read("dcm/s0003.dcm").size() / 2);
       }},
      // What must read, without a library's line on stderr: a JPEG 2000 series (GDCM's
      // codec warns on stderr about streams it decodes fine).
      // The kit's range, -1827 .. -174 HU, is read back through the JPEG 2000 codec.
      {"DicomJpeg2000SeriesReadsQuietly",
       D,
       info + "j2k > o.txt && grep -q 'range       -1827 .. -174' o.txt && rm o.txt",
       {},
       [](auto& k) {
         sh(k, "mkdir plain j2k");
         writeDicomSeries(k.file("plain"), "s", kitVolume(), 1, -2048);
         sh(k,
            "for f in plain/*.dcm; do gdcmconv --j2k $f j2k/$(basename $f) || exit 1; done"
            " >/dev/null 2>&1 && rm -r plain");
       },
       0},
      // Images and text files
      {"ComparePngCut",
       D,
       "volray compare good.png c.png",
       {"c.png"},
       [](auto& k) { k.write("c.png", k.read("good.png").substr(0, 60)); }},
      {"ComparePngWithACorruptChunk",
       D,
       "volray compare good.png c.png",
       {"c.png"},
       [](auto& k) {
         std::string png = k.read("good.png");
         k.write("c.png", png.substr(0, 40) + std::string(20, 'Z') + png.substr(60));
       }},
      {"CompareEmptyImage",
       D,
       "volray compare good.png e.png",
       {"e.png"},
       [](auto& k) { k.write("e.png", ""); }},
      {"CompareExrCut",
       D,
       "volray compare c.exr good.png",
       {"c.exr"},
       [](auto& k) {
         Image image(16, 16);
         writeImage(k.file("c.exr"), image);
         k.truncate("c.exr", k.read("c.exr").size() - 40);
       }},
      {"CompareTiffCut",
       D,
       "volray compare c.tif good.png",
       {"c.tif"},
       [](auto& k) {
         Image image(64, 64);
         for (std::size_t p = 0; p < image.pixels.size(); ++p)
           image.pixels[p] = glm::vec4(p % 7 / 7.0f);
         writeImage(k.file("c.tif"), image);
         k.truncate("c.tif", k.read("c.tif").size() / 2);
       }},
      {"SceneJsonCut",
       D,
       render + "scene.json -o out.png",
       {"scene.json"},
       [](auto& k) { k.truncate("scene.json", 40); }},
      {"TransferFunctionJsonCut",
       D,
       render + "p.vti --tf tf.json -o out.png",
       {"tf.json"},
       [](auto& k) { k.truncate("tf.json", 100); }},
      {"SlicerVpFewerValuesThanItsCount",
       D,
       render + "p.vti --tf t.vp -o out.png",
       {"t.vp"},
       [](auto& k) {
         k.write("t.vp", "1\n1\n0\n12 0 0 500 0.5 1000 1\n4 0 0 1000 1\n12 0 0 0 0 1000 1 1 1\n");
       }},
      {"ParaViewPointsNotInFours",
       D,
       render + "p.vti --tf pv.json -o out.png",
       {"pv.json"},
       [](auto& k) {
         k.write("pv.json", R"([{"Name": "x", "RGBPoints": [0, 0, 0, 0, 1000, 1, 1],)"
                            R"( "Points": [0, 0, 0.5, 0, 1000, 1, 0.5]}])");
       }},
      {"ManifestJsonCut",
       D,
       "volray batch m.json",
       {"m.json"},
       [](auto& k) {
         k.write("m.json", R"({"jobs": [{"scene": "scene.json", "output": "o.png")");
       }},
  };
}

}  // namespace volray::robustness
