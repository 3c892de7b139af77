#include "app/view/recent_files.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/file_write.hpp"
#include "core/json_fields.hpp"
#include "core/transfer_function.hpp"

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

std::string configFolder() {
  namespace fs = std::filesystem;
  const char* config = std::getenv("XDG_CONFIG_HOME");
  if (config && fs::path(config).is_absolute()) return (fs::path(config) / "volray").string();
  const char* home = std::getenv("HOME");
  if (home && fs::path(home).is_absolute()) return (fs::path(home) / ".config" / "volray").string();
  return "";
}

std::string RecentFiles::defaultFile() {
  std::string folder = configFolder();
  return folder.empty() ? "" : (std::filesystem::path(folder) / "recent.json").string();
}

std::vector<std::string> listUserPresets(const std::string& folder) {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  std::error_code ec;
  if (folder.empty() || !fs::is_directory(folder, ec)) return paths;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    std::string ext = it->path().extension().string();
    if ((ext == ".json" || ext == ".vp") && it->is_regular_file(ec)) paths.push_back(it->path());
    if (paths.size() >= 256) break;  // a bound on a folder we do not own
  }
  std::sort(paths.begin(), paths.end());
  if (paths.size() > 64) paths.resize(64);
  return paths;
}

std::string saveUserPreset(const std::string& folder, const std::string& name,
                           const TransferFunction& tf) {
  bool ok = !name.empty() && name.size() <= 64 &&
            name.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyz"
                "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_ ") == std::string::npos;
  if (!ok)
    throw Error("preset name \"" + name + "\"", "use 1 to 64 letters, digits, '-', '_' or spaces");
  if (folder.empty()) throw Error("save as preset", "no config folder (HOME is not set)");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw Error(folder, "cannot make the presets folder: " + ec.message());
  std::string path = (std::filesystem::path(folder) / (name + ".json")).string();
  Json json = tf.toJson();
  json["name"] = name;
  writeTextFile(path, json.dump(2) + "\n");
  return path;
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
