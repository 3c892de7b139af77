// volray tf NAME_OR_FILE -o OUT [--format volray|paraview|slicer|slicer-json]: export a preset, or
// convert between volray, ParaView and 3D Slicer transfer-function files.
#include <cstdio>
#include <sstream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/tf_formats.hpp"

namespace volray {

namespace {

struct TfFlags {
  std::string input, output, format, range = "0,1";
};

void runTf(const TfFlags& f) {
  double lo = 0, hi = 1;
  char comma = 0;
  std::istringstream s(f.range);
  if (!(s >> lo >> comma >> hi) || comma != ',' || !(hi > lo))
    throw Error("--range", "\"" + f.range + "\" is not LO,HI with LO < HI");
  refuseOutputOverInput(f.output, f.input);
  TransferFunction tf = loadTransferFunction(f.input, lo, hi);
  TfFormat format = enumFromName<TfFormat>(f.format).value_or(TfFormat::volray);
  if (f.format.empty()) format = tfFormatOfPath(f.output).value_or(format);
  writeTransferFunctionFile(f.output, tf, format);
  std::printf("%s: %zu colour and %zu opacity points, %s format\n", f.output.c_str(),
              tf.color.size(), tf.opacity.size(), toString(format));
}

}  // namespace

Command addTfCommand(CLI::App& app) {
  auto f = std::make_shared<TfFlags>();
  CLI::App* sub = app.add_subcommand("tf", "Export a preset or convert a transfer function file");
  sub->add_option("input", f->input,
                  "Preset name, or a volray / ParaView (.json) / Slicer (.vp, .vp.json) file")
      ->required();
  sub->add_option("-o,--output", f->output, "Output file")->required();
  sub->add_option(
         "--format", f->format,
         "volray (default), paraview, slicer (default for .vp) or slicer-json (for .vp.json)")
      ->check(CLI::IsMember(enumNameList<TfFormat>()));
  sub->add_option("--range", f->range,
                  "LO,HI data range for presets in normalised intensity (0,1)");
  return {sub, [f] { runTf(*f); }};
}

}  // namespace volray
