// Class 4: bounded work. Work past what the backend runs (llvmpipe's 65535 loop
// iterations a pixel, the pixel and side limits), past what memory holds, or with no end
// (a pipe that never delivers, a link loop, a window with no display) is refused with the
// number, and soon: the runner kills a case after 60 s and reports it as hung.
#include <sys/stat.h>

#include <filesystem>

#include "robustness/robustness.hpp"

namespace volray::robustness {

namespace {

const Defect B = Defect::boundedWork;

void fifo(const Kit& k, const std::string& name) {
  if (mkfifo(k.file(name).c_str(), 0600) != 0) std::abort();
}

}  // namespace

std::vector<Case> boundedWorkCases() {
  const std::string render = "volray render p.vti -o out.png ";
  return {
      {"StepPastTheLoopBound", B, render + "--size 16x16 --step 1e-6", {"--step", "at least"}},
      // A step so small that its count of segments overflows an integer: the message still
      // reads (no -9223372036854775808 segments, no 0.000000 mm).
      {"StepFarPastTheLoopBound", B, render + "--size 16x16 --step 1e-300",
       {"--step", "at least"}},
      {"StepInVoxelsPastTheLoopBound",
       B,
       render + "--size 16x16 --step 0.00001v",
       {"--step", "at least"}},
      {"ShadowStepPastTheLoopBound",
       B,
       render + "--size 16x16 --model single-scattering --step 0.01 --shadow-step 0.01",
       {"step"}},
      {"PixelsPastTheFramebufferBound", B, render + "--size 16384x16384", {"--size", "pixels"}},
      {"SidePastTheContextBound", B, render + "--size 40000x16", {"--size", "limit"}},
      {"RepeatPastItsBound", B, render + "--size 8x8 --repeat 1000000", {"--repeat"}},
      {"BenchRepeatPastItsBound",
       B,
       "volray bench p.vti --sweep step=1 --repeat 1000000",
       {"--repeat"}},
      {"BenchSweepPastItsBound",
       B,
       "volray bench p.vti --size 8x8 --sweep step=$(seq -s, 1 400) --sweep "
       "azimuth=$(seq -s, 1 400)",
       {"--sweep", "160000"}},
      {"OrbitPastItsBound",
       B,
       "volray batch --scene scene.json p.vti --orbit 1000000 -o 'o{frame}.png'",
       {"--orbit"}},
      {"ReferenceToleranceFloor",
       B,
       "volray reference p.vti --size 8x8 -o r.exr --tolerance 1e-10",
       {"--tolerance"}},
      {"ReferenceThreadCap",
       B,
       "volray reference p.vti --size 8x8 -o r.exr --threads 100000",
       {"--threads"}},
      {"ReferencePixelsPastTheBound",
       B,
       "volray reference p.vti --size 16384x16384 -o r.exr",
       {"--size"}},
      {"InfoOfAPipe",
       B,
       "volray info f.nii",
       {"f.nii", "regular file"},
       [](const Kit& k) { fifo(k, "f.nii"); }},
      {"RenderOfAPipe",
       B,
       "volray render f.vti -o out.png",
       {"f.vti"},
       [](const Kit& k) { fifo(k, "f.vti"); }},
      {"SceneFileIsAPipe",
       B,
       "volray render p.vti --scene f.json -o out.png",
       {"f.json"},
       [](const Kit& k) { fifo(k, "f.json"); }},
      {"SceneAsInputIsAPipe",
       B,
       "volray render f.json -o out.png",
       {"f.json"},
       [](const Kit& k) { fifo(k, "f.json"); }},
      {"TransferFunctionIsAPipe",
       B,
       "volray render p.vti --tf f.json -o out.png",
       {"f.json"},
       [](const Kit& k) { fifo(k, "f.json"); }},
      {"SlicerVpIsAPipe",
       B,
       "volray render p.vti --tf f.vp -o out.png",
       {"f.vp"},
       [](const Kit& k) { fifo(k, "f.vp"); }},
      {"ManifestIsAPipe",
       B,
       "volray batch f.json",
       {"f.json"},
       [](const Kit& k) { fifo(k, "f.json"); }},
      {"CompareOfAPipe",
       B,
       "volray compare good.png f.png",
       {"f.png"},
       [](const Kit& k) { fifo(k, "f.png"); }},
      {"ScenesVolumeIsAPipe",
       B,
       "volray render s.json -o out.png",
       {"f.vti"},
       [](const Kit& k) {
         fifo(k, "f.vti");
         k.write("s.json", R"({"volume": "f.vti"})");
       }},
      {"RawFileIsAPipe",
       B,
       "volray info f.raw --raw-dims 2,2,2 --raw-type u8",
       {"f.raw"},
       [](const Kit& k) { fifo(k, "f.raw"); }},
      {"MetaImageDataFileIsAPipe",
       B,
       "volray info d.mhd",
       {"d"},
       [](const Kit& k) {
         std::string text = k.read("p.mha");
         k.write("d.mhd",
                 text.substr(0, text.find("ElementDataFile")) + "ElementDataFile = f.raw\n");
         fifo(k, "f.raw");
       }},
      {"NrrdDataFileIsAPipe",
       B,
       "volray info d.nhdr",
       {"d"},
       [](const Kit& k) {
         k.write("d.nhdr",
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                 "endian: little\ndata file: f.raw\n");
         fifo(k, "f.raw");
       }},
      {"AnalyzeImageIsAPipe",
       B,
       "volray info a.hdr",
       {"a"},
       [](const Kit& k) {
         std::string header = k.read("p.nii").substr(0, 348);
         header.replace(344, 4, std::string(4, '\0'));
         k.write("a.hdr", header);
         fifo(k, "a.img");
       }},
      {"InfoOfDevZero", B, "volray info /dev/zero", {"/dev/zero"}},
      {"InfoOfDevUrandomAsNifti",
       B,
       "volray info u.nii",
       {"u.nii"},
       [](const Kit& k) { std::filesystem::create_symlink("/dev/urandom", k.file("u.nii")); }},
      {"ALinkLoop",
       B,
       "volray info a.vti",
       {"a.vti", "symbolic links"},
       [](const Kit& k) {
         std::filesystem::create_symlink("b.vti", k.file("a.vti"));
         std::filesystem::create_symlink("a.vti", k.file("b.vti"));
       }},
      {"ASceneThatIsItsOwnVolume",
       B,
       "volray render s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", R"({"volume": "s.json"})"); }},
      {"VtiDeclaringTerabytes",
       B,
       "volray info h.vti",
       {"h.vti"},
       [](const Kit& k) {
         k.write("h.vti", k.read("p.vti"));
         k.replace("h.vti", "WholeExtent=\"0 11 0 9 0 7\"",
                   "WholeExtent=\"0 99999 0 99999 0 9999\"");
       }},
      {"NiftiDeclaringTerabytes",
       B,
       "volray info h.nii",
       {"h.nii"},
       [](const Kit& k) {
         std::string bytes = k.read("p.nii");
         for (int a = 1; a <= 3; ++a) bytes[40 + 2 * a] = 0x30, bytes[41 + 2 * a] = 0x75;  // 30000
         k.write("h.nii", bytes);
       }},
      {"MetaImageDeclaringTerabytes",
       B,
       "volray info h.mha",
       {"h.mha"},
       [](const Kit& k) {
         k.write("h.mha", k.read("p.mha"));
         k.replace("h.mha", "DimSize = 12 10 8", "DimSize = 30000 30000 30000");
       }},
      {"LegacyVtkDeclaringTerabytes",
       B,
       "volray info h.vtk",
       {"h.vtk"},
       [](const Kit& k) {
         k.write("h.vtk", k.read("p.vtk"));
         k.replace("h.vtk", "DIMENSIONS 12 10 8", "DIMENSIONS 30000 30000 30000");
       }},
      {"RawDeclaringTerabytes",
       B,
       "volray info v.raw --raw-dims 30000,30000,30000 --raw-type u8",
       {"v.raw"},
       [](const Kit& k) { k.write("v.raw", std::string(8, 'a')); }},
      {"MemoryLimitBelowTheVolume",
       B,
       "VOLRAY_MAX_VOLUME_MB=0.001 volray info p.vti",
       {"p.vti", "limit"}},
      {"ViewWithoutADisplay",
       B,
       "DISPLAY= WAYLAND_DISPLAY= volray view p.vti",
       {"cannot open a window"}},
  };
}

}  // namespace volray::robustness
