// Runs every case of the adversarial suite (robustness.hpp) and checks it the one way.
#include "robustness/robustness.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/image.hpp"
#include "io/image_io.hpp"
#include "io/volume_reader.hpp"
#include "support/phantoms.hpp"

#ifndef VOLRAY_EXE
#error "VOLRAY_EXE must be defined by the build"
#endif

namespace volray::robustness {

namespace fs = std::filesystem;

void Kit::write(const std::string& name, const std::string& bytes) const {
  std::ofstream out(file(name), std::ios::binary);
  out << bytes;
  if (!out.flush()) ADD_FAILURE() << "could not write " << file(name);
}

std::string Kit::read(const std::string& name) const {
  std::ifstream in(file(name), std::ios::binary);
  if (!in) ADD_FAILURE() << "no kit file " << name;
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void Kit::replace(const std::string& name, const std::string& from, const std::string& to) const {
  std::string bytes = read(name);
  auto at = bytes.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << name << " holds no \"" << from << "\"";
    return;
  }
  write(name, bytes.replace(at, from.size(), to));
}

void Kit::truncate(const std::string& name, std::size_t size) const {
  std::string bytes = read(name);
  if (size >= bytes.size()) ADD_FAILURE() << name << " is only " << bytes.size() << " bytes";
  write(name, bytes.substr(0, size));
}

void Kit::patch(const std::string& name, std::size_t offset, const std::string& bytes) const {
  std::string all = read(name);
  if (offset + bytes.size() > all.size()) ADD_FAILURE() << name << ": patch past its end";
  write(name, all.replace(offset, bytes.size(), bytes));
}

std::string Kit::gzipped(const std::string& bytes) const {
  write("gzipped.tmp", bytes);
  if (std::system(("cd " + dir_ + " && gzip -n gzipped.tmp").c_str()) != 0)
    ADD_FAILURE() << "gzip failed in " << dir_;
  std::string gz = read("gzipped.tmp.gz");
  std::filesystem::remove(file("gzipped.tmp.gz"));
  return gz;
}

// int16 values over the CT range, different in every voxel (as a scanner writes them).
Volume kitVolume() {
  return test::makeVolume(
      {12, 10, 8}, {0.8, 0.8, 1.5}, {-4.4, -3.6, -5.25},
      [](const glm::dvec3& p) { return std::round(-1000 + 60 * p.x + 25 * p.y + 90 * p.z); },
      ScalarType::i16);
}

namespace {

void makeKit(const Kit& kit) {
  static const Volume volume = kitVolume();
  for (const char* name : {"p.vti", "p.nii", "p.mha", "p.vtk"}) writeVolume(kit.file(name), volume);
  kit.write("scene.json", R"({"volume": "p.vti", "transfer_function": "ct-bone",)"
                          R"( "render": {"width": 64, "height": 64}})"
                          "\n");
  std::ifstream preset(std::string(VOLRAY_SOURCE_DIR) + "/data/presets/ct-bone.json");
  kit.write("tf.json", std::string((std::istreambuf_iterator<char>(preset)), {}));
  Image image(8, 8);
  for (auto& p : image.pixels) p = glm::vec4(0.25f, 0.5f, 0.75f, 1.0f);
  writeImage(kit.file("good.png"), image);
}

// What a folder holds, by relative path: each entry's type and bytes (a link's target).
using Listing = std::map<std::string, std::string>;

Listing listing(const fs::path& dir) {
  Listing out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const fs::path& p = it->path();
    std::string key = p.lexically_relative(dir).string();
    auto status = fs::symlink_status(p);
    if (fs::is_symlink(status)) {
      out[key] = "link -> " + fs::read_symlink(p).string();
    } else if (fs::is_regular_file(status)) {
      std::ifstream in(p, std::ios::binary);
      out[key] = "file " + std::string((std::istreambuf_iterator<char>(in)), {});
    } else {
      out[key] = fs::is_directory(status) ? "folder" : "special";
    }
  }
  return out;
}

std::string fileText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// "volray " where a command word starts becomes the program's path, run under
// VOLRAY_WRAPPER when it is set (tools/dev/valgrind_reads.sh: "valgrind -q --error-exitcode=99").
std::string withProgram(std::string cmd) {
  const char* wrapper = std::getenv("VOLRAY_WRAPPER");
  const std::string exe = (wrapper && *wrapper ? std::string(wrapper) + " " : "") + VOLRAY_EXE;
  for (std::size_t at = 0; (at = cmd.find("volray ", at)) != std::string::npos;) {
    char before = at ? cmd[at - 1] : ' ';
    if (std::isalnum(static_cast<unsigned char>(before)) || std::strchr("/._-", before)) {
      at += 7;
      continue;
    }
    cmd.replace(at, 6, exe);
    at += exe.size();
  }
  return cmd;
}

// Texts that mean a library spoke, or the program died, rather than volray explaining.
void expectNoNoise(const std::string& text, const std::string& where) {
  static const std::regex noise(
      R"(\[json\.exception|filesystem error|ERROR: In |Warning: In |vtkOutputWindow|MetaImage:)"
      R"(|MetaObject:|M_Read|libpng|terminate called|what\(\)|Segmentation|Aborted|AddressSanitizer)"
      R"(|LeakSanitizer|runtime error:|std::|basic_string|\bsto(i|l|ul|ull|f|d)\b)"
      R"(|volray: volray:)");
  // A number of 21 digits in a message is a range bound printed whole (1.8e308 has 309);
  // on stdout it may be a DICOM UID.
  static const std::regex digits("[0-9]{21,}");
  // Numbers no person can read: an integer that overflowed, a small value printed to six
  // decimals as zero, an infinity where a bound was meant.
  static const std::regex unreadable(R"(-?9223372036854775808|\b0\.000000 mm\b|\binf mm\b)");
  std::smatch m;
  EXPECT_FALSE(std::regex_search(text, m, noise)) << where << " holds \"" << m.str() << "\"";
  if (where == "stderr") {
    EXPECT_FALSE(std::regex_search(text, m, digits)) << where << " holds \"" << m.str() << "\"";
    EXPECT_FALSE(std::regex_search(text, m, unreadable)) << where << " holds \"" << m.str() << "\"";
  }
  for (unsigned char c : text)
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      ADD_FAILURE() << where << " holds control character " << int(c);
      break;
    }
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<Case> allCases() {
  std::vector<Case> all;
  for (auto cases : {writeCases(), declaredSizeCases(), numberCases(), boundedWorkCases(),
                     memorySafetyCases(), messageCases()})
    all.insert(all.end(), cases.begin(), cases.end());
  return all;
}

}  // namespace

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

namespace {

class Robustness : public ::testing::TestWithParam<Case> {};

TEST_P(Robustness, FailsCleanly) {
  const Case& c = GetParam();
  const fs::path root = fs::temp_directory_path() /
                        ("volray-robustness-" + c.name + "-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path dir = root / "case";
  fs::create_directories(dir);
  Kit kit(dir.string());
  makeKit(kit);
  if (c.setup) c.setup(kit);
  const Listing before = listing(dir);

  // A bound on every case: a hang is a defect, reported as one (status 124). stdout and
  // stderr reach their files through `cat`s started outside the case, so a case's
  // `ulimit -f` limits what volray writes, not its messages. `timeout` signals its whole
  // process group, so a case must not start jobs of their own (set -m) but where it has to.
  std::ofstream(root / "case.sh") << "cd " << dir << " || exit 99\n"
                                  << withProgram(c.command) << "\n";
  std::ofstream(root / "run.sh") << "set -o pipefail\n{ timeout -k 5 60 bash " << root / "case.sh"
                                 << " 2>&3 | cat >" << root / "stdout"
                                 << "; } 3>&1 | cat >" << root / "stderr"
                                 << "\n";
  int raw = std::system(("bash " + (root / "run.sh").string()).c_str());
  int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  const std::string out = fileText(root / "stdout"), err = fileText(root / "stderr");
  const Listing after = listing(dir);
  if (!std::getenv("VOLRAY_KEEP_CASES")) fs::remove_all(root);  // kept to look into a case

  SCOPED_TRACE(c.command + "\nstderr: " + err);
  ASSERT_NE(status, 124) << "hung: killed after 60 s";
  EXPECT_EQ(status, c.status);
  expectNoNoise(err, "stderr");
  expectNoNoise(out, "stdout");

  // Killed by a signal (status 128 + N): there is no message to check, only what is left.
  if (c.status != 0 && c.status <= 128) {
    auto errLines = lines(err);
    ASSERT_FALSE(errLines.empty()) << "no message";
    if (!c.progress) {
      EXPECT_EQ(errLines.size(), 1u) << "one line";
    }
    const std::string& line = errLines.back();
    EXPECT_EQ(line.rfind("volray: ", 0), 0u) << line;
    EXPECT_LE(line.size(), 600u) << line;
    for (const auto& name : c.names) EXPECT_NE(line.find(name), std::string::npos) << name;
  }
  if (c.status != 0) {
    // Nothing written, nothing changed, no temporary left.
    for (const auto& [path, what] : after)
      if (!before.count(path)) ADD_FAILURE() << "left " << path;
    for (const auto& [path, what] : before) {
      auto it = after.find(path);
      if (it == after.end()) {
        ADD_FAILURE() << "removed " << path;
      } else if (it->second != what) {
        ADD_FAILURE() << "changed " << path;
      }
    }
  } else {
    for (const auto& name : c.leaves) EXPECT_TRUE(after.count(name)) << "no " << name;
    auto allowed = [&](const std::string& path) {
      for (const auto& name : c.leaves)
        if (path == name || path.rfind(name + "/", 0) == 0) return true;
      return false;
    };
    for (const auto& [path, what] : after)
      if (!allowed(path) && (!before.count(path) || before.at(path) != what))
        ADD_FAILURE() << "unexpected change to " << path;
    for (const auto& [path, what] : before)
      if (!after.count(path) && !allowed(path)) ADD_FAILURE() << "removed " << path;
  }
}

// One instantiation per class: ctest -R Writes, DeclaredSizes, ... picks a class.
const auto caseName = [](const auto& test) { return test.param.name; };
INSTANTIATE_TEST_SUITE_P(Writes, Robustness, ::testing::ValuesIn(writeCases()), caseName);
INSTANTIATE_TEST_SUITE_P(DeclaredSizes, Robustness, ::testing::ValuesIn(declaredSizeCases()),
                         caseName);
INSTANTIATE_TEST_SUITE_P(Numbers, Robustness, ::testing::ValuesIn(numberCases()), caseName);
INSTANTIATE_TEST_SUITE_P(BoundedWork, Robustness, ::testing::ValuesIn(boundedWorkCases()),
                         caseName);
INSTANTIATE_TEST_SUITE_P(MemorySafety, Robustness, ::testing::ValuesIn(memorySafetyCases()),
                         caseName);
INSTANTIATE_TEST_SUITE_P(Messages, Robustness, ::testing::ValuesIn(messageCases()), caseName);

// The suite's size per class, as the issue asks: at least 150 cases over the six classes.
TEST(RobustnessSuite, CoversEveryClass) {
  std::map<Defect, int> count;
  for (const Case& c : allCases()) ++count[c.defect];
  int total = 0;
  for (int d = 0; d <= int(Defect::messages); ++d) {
    EXPECT_GE(count[Defect(d)], 5) << "class " << d + 1;
    total += count[Defect(d)];
  }
  EXPECT_GE(total, 150);
  std::printf(
      "cases: writes %d, declared sizes %d, numbers %d, bounded work %d, memory %d, "
      "messages %d; %d in all\n",
      count[Defect::writes], count[Defect::declaredSizes], count[Defect::numbers],
      count[Defect::boundedWork], count[Defect::memorySafety], count[Defect::messages], total);
}

}  // namespace
}  // namespace volray::robustness
