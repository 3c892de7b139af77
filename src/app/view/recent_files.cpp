#include "app/view/recent_files.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/json_fields.hpp"

namespace volray::view {

RecentFiles RecentFiles::load(const std::string& file, std::string* problem) {
  RecentFiles list;
  std::error_code ec;
  if (file.empty() || !std::filesystem::is_regular_file(file, ec)) return list;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Json json = Json::parse(text.str(), nullptr, false);
  if (!json.is_array()) {
    if (problem) *problem = file + ": not a JSON array of paths; starting a new list";
    return list;
  }
  for (const Json& entry : json)
    if (entry.is_string() && list.paths_.size() < kLimit) list.paths_.push_back(entry);
  return list;
}

std::string RecentFiles::defaultFile() {
  namespace fs = std::filesystem;
  const char* config = std::getenv("XDG_CONFIG_HOME");
  if (config && fs::path(config).is_absolute())
    return (fs::path(config) / "volray" / "recent.json").string();
  const char* home = std::getenv("HOME");
  if (home && fs::path(home).is_absolute())
    return (fs::path(home) / ".config" / "volray" / "recent.json").string();
  return "";
}

void RecentFiles::add(const std::string& path) {
  std::error_code ec;
  std::string absolute = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) absolute = path;
  paths_.erase(std::remove(paths_.begin(), paths_.end(), absolute), paths_.end());
  paths_.insert(paths_.begin(), absolute);
  if (paths_.size() > kLimit) paths_.resize(kLimit);
}

void RecentFiles::save(const std::string& file) const {
  if (file.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(file).parent_path(), ec);
  if (ec) throw Error(file, "cannot make its folder: " + ec.message());
  writeTextFile(file, Json(paths_).dump(1) + "\n");
}

}  // namespace volray::view
