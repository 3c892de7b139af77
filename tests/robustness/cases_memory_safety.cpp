// Class 5: memory safety. Corrupt compressed streams, garbage where a decoder expects
// structure, sizes that would overflow an allocation, nesting without end: each is an
// error naming the file, never a crash, a garbled message or a read past a buffer. These
// are the cases that matter most under tools/dev/sanitize.sh (AddressSanitizer + UBSan), which
// runs this suite too.
#include <zlib.h>

#include <cstdint>

#include "core/volume.hpp"
#include "io/volume_reader.hpp"
#include "robustness/robustness.hpp"

namespace volray::robustness {

namespace {

const Defect M = Defect::memorySafety;

void sh(const Kit& k, const std::string& cmd) {
  if (std::system(("cd " + k.dir() + " && " + cmd).c_str()) != 0) std::abort();
}

std::string be32(std::uint32_t v) {
  return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

// A PNG chunk with its CRC, so a decoder reads it as well formed.
std::string chunk(const std::string& type, const std::string& data) {
  std::string body = type + data;
  auto crc = crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()));
  return be32(std::uint32_t(data.size())) + body + be32(std::uint32_t(crc));
}

// A well-formed PNG that declares width x height pixels and holds almost none of them.
std::string hugePng(std::uint32_t width, std::uint32_t height) {
  std::string ihdr = be32(width) + be32(height) + std::string("\x08\x02\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
         chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8)) + chunk("IEND", "");
}

// `bytes` with `count` bytes from `from` replaced by `fill`.
std::string overwrite(std::string bytes, std::size_t from, std::size_t count, char fill) {
  for (std::size_t k = from; k < from + count && k < bytes.size(); ++k) bytes[k] = fill;
  return bytes;
}

}  // namespace

std::vector<Case> memorySafetyCases() {
  const std::string info = "volray info ";
  return {
      {"NiftiGzipWithACorruptStream",
       M,
       info + "c.nii.gz",
       {"c.nii.gz", "gzip"},
       [](const Kit& k) {
         k.write("c.nii.gz", overwrite(k.gzipped(k.read("p.nii")), 40, 60, '\x55'));
       }},
      {"NiftiGzipThatIsText",
       M,
       info + "t.nii.gz",
       {"t.nii.gz"},
       [](const Kit& k) { k.write("t.nii.gz", "this is not gzip at all\n"); }},
      {"NiftiGzipOfText",
       M,
       info + "t.nii.gz",
       {"t.nii.gz"},
       [](const Kit& k) { k.write("t.nii.gz", k.gzipped(std::string(1000, 'x'))); }},
      {"VtiBase64Garbage",
       M,
       info + "p.vti",
       {"p.vti"},
       [](const Kit& k) {
         std::string vti = k.read("p.vti");
         auto at = vti.find('_', vti.find("<AppendedData")) + 30;
         k.write("p.vti", overwrite(vti, at, 200, '!'));
       }},
      {"VtiCompressedBlockCorrupt",
       M,
       info + "p.vti",
       {"p.vti"},
       [](const Kit& k) {
         std::string vti = k.read("p.vti");
         auto at = vti.find('_', vti.find("<AppendedData")) + 40;
         k.write("p.vti", overwrite(vti, at, 400, 'A'));
       }},
      {"VtiRawCompressedCorrupt",
       M,
       info + "r.vti",
       {"r.vti"},
       [](const Kit& k) {
         writeVtiWithLayout(k.file("r.vti"), kitVolume(), {false, true});
         std::string vti = k.read("r.vti");
         auto at = vti.find('_', vti.find("<AppendedData")) + 24;
         k.write("r.vti", overwrite(vti, at, 300, '\x7f'));
       }},
      {"MetaImageZlibCorrupt",
       M,
       info + "z.mha",
       {"z.mha"},
       [](const Kit& k) {
         std::string text = k.read("p.mha");
         std::string header = text.substr(0, text.find("ElementDataFile"));
         header.replace(header.find("CompressedData = False"), 22,
                        "CompressedData = True\nCompressedDataSize = 300");
         k.write("z.mha", header + "ElementDataFile = LOCAL\n" + std::string("\x78\x9c", 2) +
                              std::string(298, '\x13'));
       }},
      {"NrrdGzipCorrupt",
       M,
       info + "g.nrrd",
       {"g.nrrd"},
       [](const Kit& k) {
         std::string gz = overwrite(k.gzipped(std::string(1920, '\x02')), 20, 10, '\x66');
         k.write("g.nrrd",
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: 12 10 8\nencoding: gzip\n"
                 "endian: little\n\n" +
                     gz);
       }},
      {"DicomMagicThenGarbage",
       M,
       info + "dcm",
       {"dcm"},
       [](const Kit& k) {
         sh(k, "mkdir dcm");
         std::string junk(2000, '\xff');
         k.write("dcm/x.dcm", std::string(128, '\0') + "DICM" + junk);
       }},
      {"DicomOneGarbageFileInASeries",
       M,
       info + "dcm",
       {"dcm"},
       [](const Kit& k) {
         sh(k, "mkdir dcm");
         writeDicomSeries(k.file("dcm"), "s", kitVolume(), 1, -2048);
         std::string slice = k.read("dcm/s0004.dcm");
         k.write("dcm/s0004.dcm", overwrite(slice, 132, 400, '\xee'));
       }},
      {"PngDeclaringTenBillionPixels",
       M,
       "volray compare good.png h.png",
       {"h.png"},
       [](const Kit& k) { k.write("h.png", hugePng(100000, 100000)); }},
      {"PngDeclaringAZeroWidth",
       M,
       "volray compare good.png h.png",
       {"h.png"},
       [](const Kit& k) { k.write("h.png", hugePng(0, 8)); }},
      {"PngWithAnEmptyIdat",
       M,
       "volray compare good.png h.png",
       {"h.png"},
       [](const Kit& k) { k.write("h.png", hugePng(8, 8)); }},
      {"InfoOfAPngNotWrittenByVolray",
       M,
       "volray info h.png",
       {"h.png"},
       [](const Kit& k) { k.write("h.png", hugePng(100000, 100000)); }},
      {"SceneNestedAHundredThousandDeep",
       M,
       "volray render s.json -o out.png",
       {"s.json"},
       [](const Kit& k) {
         k.write("s.json", R"({"volume": "p.vti", "render": )" + std::string(100000, '[') +
                               std::string(100000, ']') + "}");
       }},
      {"SceneOpenedAHundredThousandDeep",
       M,
       "volray render s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", std::string(100000, '[')); }},
      {"SceneWithANulByte",
       M,
       "volray render s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", std::string("{\"volume\": \"p.v\0ti\"}", 20)); }},
      {"SceneNotUtf8",
       M,
       "volray render s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", "{\"volume\": \"p\xff\xfe.vti\"}"); }},
      {"SlicerVpNegativeCount",
       M,
       "volray render p.vti --tf t.vp -o out.png",
       {"t.vp"},
       [](const Kit& k) {
         k.write("t.vp", "1\n1\n0\n-4 0 0 1 1\n4 0 0 1 1\n-8 0 0 0 0 1 1 1 1\n");
       }},
      {"SlicerVpCountOfABillion",
       M,
       "volray render p.vti --tf t.vp -o out.png",
       {"t.vp"},
       [](const Kit& k) {
         k.write("t.vp", "1\n1\n0\n1000000000 0 0\n4 0 0 1 1\n8 0 0 0 0 1 1 1 1\n");
       }},
      {"ParaViewPointsAsText",
       M,
       "volray render p.vti --tf pv.json -o out.png",
       {"pv.json"},
       [](const Kit& k) {
         k.write("pv.json", R"([{"Name": "x", "RGBPoints": ["a", 0, 0, 0, 1000, 1, 1, 1]}])");
       }},
      {"ParaViewEmptyPreset",
       M,
       "volray render p.vti --tf pv.json -o out.png",
       {"pv.json"},
       [](const Kit& k) { k.write("pv.json", "[]"); }},
      {"EveryVoxelNaN",
       M,
       info + "n.raw --raw-dims 2,2,2 --raw-type f32",
       {"n.raw", "finite"},
       [](const Kit& k) { k.write("n.raw", std::string(32, '\xff')); }},
      {"LegacyVtkAsciiHugeNumbers",
       M,
       info + "a.vtk",
       {"a.vtk"},
       [](const Kit& k) {
         k.write(
             "a.vtk",
             "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
             "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS v short 1\nLOOKUP_TABLE "
             "default\n1 2 3 4 5 6 7 " +
                 std::string(400, '9') + "\n");
       }},
  };
}

}  // namespace volray::robustness
