// The adversarial suite (ctest -L robustness): volray run as a hostile but realistic user
// runs it — full disks, crafted files, extreme numbers, unbounded work — one case a test.
// Every case is a command that must fail cleanly, and every one is checked the same way
// (robustness_test.cpp): the exit status, one line on stderr that starts "volray: " and
// names what it must name, no library noise, and the case's folder byte for byte as it was
// (no output, no changed output, no temporary left). A few cases must succeed instead and
// say what they leave.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace volray {
struct Volume;
}

namespace volray::robustness {

// The kit's volume: 12 x 10 x 8 int16, spacing 0.8 x 0.8 x 1.5 mm.
Volume kitVolume();

// The six classes of defects the hostile-user pass found (issue 13's list).
enum class Defect { writes, declaredSizes, numbers, boundedWork, memorySafety, messages };

// The case's folder, holding the kit every case starts from:
//   p.vti, p.nii, p.mha, p.vtk   the same 12 x 10 x 8 int16 CT-like volume in four formats
//   scene.json                   {"volume": "p.vti", 64 x 64}: a scene that renders
//   tf.json                      a volray transfer function file (the ct-bone preset)
//   good.png                     an image an earlier command wrote, to be kept whole
class Kit {
 public:
  explicit Kit(std::string dir) : dir_(std::move(dir)) {}
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  const std::string& dir() const { return dir_; }
  void write(const std::string& name, const std::string& bytes) const;
  std::string read(const std::string& name) const;
  // `name`'s bytes with the first `from` replaced by `to` (the case fails if absent).
  void replace(const std::string& name, const std::string& from, const std::string& to) const;
  void truncate(const std::string& name, std::size_t size) const;
  void patch(const std::string& name, std::size_t offset, const std::string& bytes) const;
  // `bytes` as a gzip stream (gzip -n: no name or time in its header), nothing left behind.
  std::string gzipped(const std::string& bytes) const;

 private:
  std::string dir_;
};

struct Case {
  std::string name;  // the test's name: letters and digits
  Defect defect;
  // A bash command line run in the case's folder (the kit's files by their names); "volray "
  // is the program. stdout and stderr are kept apart: stderr is the message.
  std::string command;
  // What the error line must contain: the file or flag it names, and what is wrong.
  std::vector<std::string> names;
  std::function<void(const Kit&)> setup = {};  // crafted files, beside the kit
  int status = 1;
  // For cases that must succeed (status 0): the files they may add or change. Failing
  // cases leave the folder as it was.
  std::vector<std::string> leaves = {};
  // Lines stderr may hold before the error (a warning, bench's progress).
  bool progress = false;
};

std::vector<Case> writeCases();
std::vector<Case> declaredSizeCases();
std::vector<Case> numberCases();
std::vector<Case> boundedWorkCases();
std::vector<Case> memorySafetyCases();
std::vector<Case> messageCases();

}  // namespace volray::robustness
