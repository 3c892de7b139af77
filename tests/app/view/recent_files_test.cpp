#include "app/view/recent_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "support/temp_dir.hpp"

namespace volray::view {
namespace {

TEST(RecentFiles, NewestFirstWithoutDuplicatesAndBounded) {
  RecentFiles list;
  list.add("/data/a.vti");
  list.add("/data/b.nii.gz");
  list.add("/data/./a.vti");  // the same file: moves to the front
  ASSERT_EQ(list.paths().size(), 2u);
  EXPECT_EQ(list.paths()[0], "/data/a.vti");
  EXPECT_EQ(list.paths()[1], "/data/b.nii.gz");
  for (int i = 0; i < 30; ++i) list.add("/data/" + std::to_string(i) + ".vti");
  EXPECT_EQ(list.paths().size(), RecentFiles::kLimit);
  EXPECT_EQ(list.paths()[0], "/data/29.vti");
}

TEST(RecentFiles, SavedAndLoadedAgain) {
  test::TempDir dir;
  std::string file = dir.file("config/volray/recent.json");  // folders made on save
  RecentFiles list;
  list.add("/x/1.vti");
  list.add("/x/2.vti");
  list.save(file);
  RecentFiles again = RecentFiles::load(file);
  EXPECT_EQ(again.paths(), list.paths());
}

TEST(RecentFiles, ABrokenFileIsAnEmptyListAndAWarning) {
  test::TempDir dir;
  std::string file = dir.file("recent.json");
  std::ofstream(file) << "{ not json";
  std::string problem;
  EXPECT_TRUE(RecentFiles::load(file, &problem).paths().empty());
  EXPECT_NE(problem.find("recent.json: not a JSON array"), std::string::npos) << problem;
  std::ofstream(file) << R"(["/a.vti", 3, null, "/b.vti"])";
  RecentFiles mixed = RecentFiles::load(file, &problem);
  EXPECT_EQ(mixed.paths(), (std::vector<std::string>{"/a.vti", "/b.vti"}));
  EXPECT_TRUE(RecentFiles::load(dir.file("missing.json")).paths().empty());
}

}  // namespace
}  // namespace volray::view

namespace volray::view {
namespace {

TEST(UserPresets, ASavedPresetIsListedAndLoadsAsItWasSaved) {
  test::TempDir dir;
  std::string folder = dir.file("presets");
  TransferFunction tf;
  tf.opacity = {{-100, 0}, {300, 0.8}};
  tf.color = {{-100, {1, 0.5, 0}}, {300, {1, 1, 1}}};
  std::string path = saveUserPreset(folder, "my bone_2", tf);
  EXPECT_EQ(listUserPresets(folder), (std::vector<std::string>{path}));
  EXPECT_EQ(loadTransferFunction(path, -1000, 1000), tf);
  for (const char* bad : {"", "../escape", "a/b", "semi;colon"})
    EXPECT_THROW(saveUserPreset(folder, bad, tf), Error) << bad;
  EXPECT_TRUE(listUserPresets(dir.file("none")).empty());
}

}  // namespace
}  // namespace volray::view
