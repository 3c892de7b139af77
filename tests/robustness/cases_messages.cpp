// Class 6: messages. One line, naming the file or flag and what is wrong: no library's
// console text, no raw exception text, no doubled "volray: volray:", no 309-digit
// bounds (the runner checks those for every case; these are the mistakes users make most).
#include "robustness/robustness.hpp"

namespace volray::robustness {

namespace {
const Defect G = Defect::messages;
}  // namespace

std::vector<Case> messageCases() {
  const std::string render = "volray render ";
  return {
      {"NoSubcommand", G, "volray </dev/null", {"subcommand"}},
      {"UnknownSubcommand", G, "volray paint p.vti", {"paint"}},
      {"UnknownFlag", G, render + "p.vti -o out.png --frobnicate", {"--frobnicate"}},
      {"MissingOutput", G, render + "p.vti", {"--output"}},
      {"FlagWithoutItsValue", G, render + "p.vti -o out.png --step", {"--step"}},
      {"MissingVolume", G, render + "gone.vti -o out.png", {"gone.vti", "no such file"}},
      // netCDF without MINC's "image" variable: VTK's "Couldn't convert NetCDF data type 0
      // signed to a VTK data type" reached the user.
      {"NetcdfWithoutAnImage",
       G,
       "volray info x.mnc",
       {"x.mnc", "not MINC 1"},
       [](const Kit& k) { k.write("x.mnc", std::string("CDF\x01", 4) + std::string(60, '\0')); }},
      {"EmptyVolumeFile",
       G,
       render + "e.vti -o out.png",
       {"e.vti", "empty"},
       [](const Kit& k) { k.write("e.vti", ""); }},
      {"UnknownVolumeExtension",
       G,
       render + "p.xyz -o out.png",
       {"p.xyz", "unsupported"},
       [](const Kit& k) { k.write("p.xyz", "1234"); }},
      {"VolumeNamedWithoutExtension",
       G,
       render + "volume -o out.png",
       {"volume"},
       [](const Kit& k) { k.write("volume", k.read("p.nii")); }},
      {"FolderWithoutDicom",
       G,
       render + "d -o out.png",
       {"d", "DICOM"},
       [](const Kit& k) {
         if (std::system(("mkdir " + k.file("d")).c_str()) != 0) std::abort();
         k.write("d/notes.txt", "hello");
       }},
      {"EmptyPathName", G, "volray info ''", {"\"\""}},
      {"NewlineInAFileName", G, "volray info \"$(printf 'a\\nb.vti')\"", {"a\\nb.vti"}},
      {"LongPathName", G, "volray info \"$(printf 'd%.0s' $(seq 5000)).vti\"", {"too long"}},
      {"UnknownPreset", G, render + "p.vti --tf ct-bones -o out.png", {"ct-bones"}},
      // Several volumes (CONTRACT §12).
      {"LabelMapWithNegativeValues",
       G,
       render + "p.vti --labels p.nii -o out.png",
       {"p.nii", "label map"}},
      {"LabelTableWithoutLabels",
       G,
       render + "p.vti --label-table t.txt -o out.png",
       {"--label-table", "--labels"}},
      {"TooManyVolumes",
       G,
       render + "five.json -o out.png",
       {"five.json", "/volumes", "at most 4"},
       [](const Kit& k) {
         k.write("five.json", R"({"volumes": [{"volume": "p.vti"}, {"volume": "p.vti"},
             {"volume": "p.vti"}, {"volume": "p.vti"}, {"volume": "p.vti"}]})");
       }},
      {"UnknownBlend", G, render + "p.vti --blend maxip -o out.png", {"--blend", "maxip"}},
      {"UnknownInterpolation",
       G,
       render + "p.vti --interpolation bicubic -o out.png",
       {"--interpolation", "bicubic"}},
      {"UnknownBackend", G, render + "p.vti --backend vulkan -o out.png", {"--backend"}},
      {"IsosurfaceWithoutIso", G, render + "p.vti --blend isosurface -o out.png", {"iso"}},
      {"ImageExtensionUnknown", G, render + "p.vti -o out.jpg", {"out.jpg", ".png"}},
      {"ImageWithoutExtension", G, render + "p.vti -o out", {"out"}},
      {"SceneUnknownField",
       G,
       render + "s.json -o out.png",
       {"s.json", "/render/stepp"},
       [](const Kit& k) { k.write("s.json", R"({"volume": "p.vti", "render": {"stepp": 1}})"); }},
      {"SceneWrongType",
       G,
       render + "s.json -o out.png",
       {"s.json", "/render/width"},
       [](const Kit& k) {
         k.write("s.json", R"({"volume": "p.vti", "render": {"width": "wide"}})");
       }},
      {"SceneIsAnArray",
       G,
       render + "s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", "[1, 2]"); }},
      {"SceneWithoutVolume",
       G,
       render + "s.json -o out.png",
       {"s.json", "volume"},
       [](const Kit& k) { k.write("s.json", R"({"render": {"width": 16}})"); }},
      {"SceneVolumeMissing",
       G,
       render + "s.json -o out.png",
       {"gone.vti"},
       [](const Kit& k) { k.write("s.json", R"({"volume": "gone.vti"})"); }},
      {"SceneEmptyObject",
       G,
       render + "s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", "{}"); }},
      {"SceneVolumeEmptyName",
       G,
       render + "s.json -o out.png",
       {"s.json"},
       [](const Kit& k) { k.write("s.json", R"({"volume": ""})"); }},
      {"TfFileUnknownField",
       G,
       render + "p.vti --tf t.json -o out.png",
       {"t.json", "/color"},
       [](const Kit& k) {
         k.write("t.json", R"({"opacity": [[0, 0], [1, 1]], "colour": [[0, 1, 1, 1]]})");
       }},
      {"TfFileOfAnotherFormat",
       G,
       render + "p.vti --tf t.txt -o out.png",
       {"t.txt"},
       [](const Kit& k) { k.write("t.txt", "0 0 0 0\n1 1 1 1\n"); }},
      {"TfExportFormatUnknown", G, "volray tf ct-bone --format vtk -o t.json", {"--format"}},
      {"CompareDifferentSizes",
       G,
       "volray compare good.png big.png",
       {"8x8", "16x16"},
       [](const Kit& k) {
         if (std::system(("cd " + k.dir() +
                          " && " VOLRAY_EXE " render p.vti --size 16x16 -o big.png >/dev/null")
                             .c_str()) != 0)
           std::abort();
       }},
      {"CompareMissingImage", G, "volray compare good.png gone.png", {"gone.png"}},
      {"InfoOfAnImageWithoutAFrame",
       G,
       "volray info t.png",
       {"t.png"},
       [](const Kit& k) { k.write("t.png", "not a png"); }},
      {"BatchManifestUnknownField",
       G,
       "volray batch m.json",
       {"m.json", "/jobs/0/scene"},
       [](const Kit& k) {
         k.write("m.json", R"({"jobs": [{"scenes": "scene.json", "output": "o.png"}]})");
       }},
      {"BatchManifestNoJobs",
       G,
       "volray batch m.json",
       {"m.json", "jobs"},
       [](const Kit& k) { k.write("m.json", R"({"jobs": []})"); }},
      {"BatchPatternWithoutFrame",
       G,
       "volray batch --scene scene.json p.vti --orbit 3 -o out.png",
       {"{frame}"}},
      {"BatchShortFormWithoutVolumes",
       G,
       "volray batch --scene scene.json -o 'o{frame}.png'",
       {"volume"}},
      {"BenchSweepUnknownKey", G, "volray bench p.vti --sweep stepp=1,2", {"--sweep", "stepp"}},
      {"BenchSweepWithoutValues", G, "volray bench p.vti --sweep step=", {"--sweep"}},
      {"InfoOfTwoSeriesWithoutSeriesFlag",
       G,
       "volray render p.vti --series 1.2.3 -o out.png",
       {"--series"}},
  };
}

}  // namespace volray::robustness
