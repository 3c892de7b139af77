// Class 1: write paths. A full disk (ulimit -f; /dev/full), an output that is a folder or
// an input, a link to a device, a signal while the file is being written: the command
// fails naming the output, and the folder is as it was (good.png whole, no temporary).
// Root ignores permissions, so read-only folders are not among them.
#include "robustness/robustness.hpp"

namespace volray::robustness {

namespace {
const Defect W = Defect::writes;
// An output path that goes through a link to /dev/full: every write fails with ENOSPC.
void linkToFull(const Kit& kit, const std::string& name) {
  kit.write("unused", "");  // (the kit's folder exists)
  std::string cmd = "ln -s /dev/full " + kit.file(name);
  if (std::system(cmd.c_str()) != 0) std::abort();
  std::remove(kit.file("unused").c_str());
}
}  // namespace

std::vector<Case> writeCases() {
  const std::string bench = "volray bench p.vti --sweep step=1,2 --size 16x16 --repeat 1 ";
  return {
      {"FullDiskKeepsAGoodPng", W, "ulimit -f 1; volray render p.vti --size 300x300 -o good.png",
       {"good.png"}},
      {"FullDiskTiff", W, "ulimit -f 1; volray render p.vti --size 300x300 -o out.tif",
       {"out.tif"}},
      {"FullDiskExr", W, "ulimit -f 1; volray render p.vti --size 300x300 -o out.exr",
       {"out.exr"}},
      {"FullDiskScene", W, "ulimit -f 1; volray render scene.json --size 300x300 -o good.png",
       {"good.png"}},
      {"RenderThroughALinkToDevFull", W, "volray render p.vti --size 16x16 -o full.png",
       {"full.png", "No space left"}, [](const Kit& k) { linkToFull(k, "full.png"); }},
      {"RenderToStdoutOnAFullDevice", W, "volray render p.vti --size 16x16 -o - >/dev/full",
       {"-", "could not write"}},
      {"RenderToAClosedStdout", W, "volray render p.vti --size 16x16 -o - >&-",
       {"could not write"}},
      {"TfOnAFullDisk", W, "ulimit -f 0; volray tf ct-bone -o bone.json", {"bone.json"}},
      {"TfParaViewOnAFullDisk", W, "ulimit -f 0; volray tf ct-bone --format paraview -o pv.json",
       {"pv.json"}},
      {"TfSlicerOnAFullDisk", W, "ulimit -f 0; volray tf ct-bone --format slicer -o bone.vp",
       {"bone.vp"}},
      {"TfToDevFull", W, "volray tf ct-bone -o /dev/full", {"/dev/full", "No space left"}},
      {"TfThroughALinkToDevFull", W, "volray tf ct-bone -o full.json", {"full.json"},
       [](const Kit& k) { linkToFull(k, "full.json"); }},
      {"BenchCsvToDevFull", W, bench + "--csv /dev/full", {"/dev/full"}, {}, 1, {}, true},
      {"BenchMarkdownToDevFull", W, bench + "--markdown /dev/full", {"/dev/full"}, {}, 1, {},
       true},
      {"BenchCsvOnAFullDisk", W, "ulimit -f 0; " + bench + "--csv points.csv", {"points.csv"},
       {}, 1, {}, true},
      {"BenchPlotOnAFullDisk", W, "ulimit -f 1; " + bench + "--plot plot.png", {"plot.png"}, {},
       1, {}, true},
      {"BenchJsonToDevFull", W, bench + "--json >/dev/full", {"standard output"}, {}, 1, {},
       true},
      {"ReferenceOnAFullDisk", W, "ulimit -f 1; volray reference p.vti --size 64x64 -o ref.exr",
       {"ref.exr"}},
      {"ReferenceErrorImageThroughALinkToDevFull", W,
       "volray reference p.vti --size 8x8 -o ref.exr --error-image err.exr", {"err.exr"},
       [](const Kit& k) { linkToFull(k, "err.exr"); }},
      {"CompareErrorImageOnAFullDisk", W,
       "ulimit -f 0; volray compare good.png good.png --error-image diff.png", {"diff.png"}},
      {"InfoToDevFull", W, "volray info p.vti >/dev/full", {"standard output"}},
      {"InfoJsonToAClosedStdout", W, "volray info p.vti --json >&-", {"standard output"}},
      {"CompareJsonToDevFull", W, "volray compare good.png good.png --json >/dev/full",
       {"standard output"}},
      {"TfOverItsInput", W, "volray tf tf.json --format paraview -o tf.json",
       {"tf.json", "is also an input"}},
      {"RenderOverItsScene", W, "volray render scene.json -o scene.json", {"scene.json"}},
      {"RenderOverItsVolume", W, "volray render p.vti -o p.vti", {"p.vti"}},
      {"RenderOverItsVolumeAsExr", W, "volray render p.exr -o p.exr --raw-dims 2,2,2 ",
       {"p.exr"}, [](const Kit& k) { k.write("p.exr", std::string(16, '\0')); }},
      {"CompareErrorImageOverAnInput", W,
       "volray compare good.png good.png --error-image good.png", {"good.png", "input"}},
      {"ReferenceOverItsErrorImage", W,
       "volray reference p.vti --size 8x8 -o same.exr --error-image same.exr", {"same.exr"}},
      {"BenchCsvOverItsMarkdown", W, bench + "--csv t.txt --markdown t.txt", {"t.txt"}},
      {"OutputIsAFolder", W, "volray render p.vti --size 16x16 -o out.png", {"out.png"},
       [](const Kit& k) { std::system(("mkdir " + k.file("out.png")).c_str()); }},
      {"OutputFolderMissing", W, "volray render p.vti --size 16x16 -o nowhere/out.png",
       {"nowhere"}},
      {"OutputBelowAFile", W, "volray render p.vti --size 16x16 -o p.nii/out.png", {"p.nii"}},
      {"TfOutputFolderMissing", W, "volray tf ct-bone -o nowhere/bone.json", {"nowhere"}},
      {"TfOutputIsAFolder", W, "volray tf ct-bone -o .", {"."}},
      {"BenchCsvFolderMissing", W, bench + "--csv nowhere/p.csv", {"nowhere"}},
      {"BatchOnAFullDisk", W,
       "ulimit -f 1; volray batch --scene scene.json p.vti --size 300x300 --orbit 2 -o "
       "'o{frame}.png'",
       {"2 view(s)"}, {}, 1, {}, true},
      {"SigtermWhileWriting", W,
       // Killed once its temporary exists: the handler removes it and dies of the signal.
       "volray render p.vti --size 4096x4096 -o big.exr & for i in $(seq 600); do "
       "ls .big*part* >/dev/null 2>&1 && break; sleep 0.05; done; kill -TERM $!; wait $!",
       {}, {}, 143},
      {"SigintWhileWriting", W,
       "volray render p.vti --size 4096x4096 -o good.png & for i in $(seq 600); do "
       "ls .good*part* >/dev/null 2>&1 && break; sleep 0.05; done; kill -INT $!; wait $!",
       {}, {}, 130},
      // What must succeed: a link stays a link, "-" is standard output.
      {"ALinkStaysALink", W,
       "mkdir real && ln -s real/image.png link.png && volray render p.vti --size 8x8 -o "
       "link.png >/dev/null 2>&1 && test -L link.png && test -s real/image.png",
       {}, {}, 0, {"real", "link.png"}},
      {"DashIsStandardOutput", W,
       "volray render p.vti --size 8x8 -o - 2>/dev/null | head -c 4 | tail -c 3 | grep -q PNG",
       {}, {}, 0},
  };
}

}  // namespace volray::robustness
