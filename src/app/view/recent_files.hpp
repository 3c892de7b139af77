// What the viewer keeps between sessions, in its config folder ($XDG_CONFIG_HOME/volray,
// else ~/.config/volray): the recent files (recent.json) and the user's presets
// (presets/NAME.json). Plain C++.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/transfer_function.hpp"

namespace volray::view {

// The config folder; empty when neither XDG_CONFIG_HOME nor HOME is an absolute path.
std::string configFolder();

// The user's presets: the TF files in FOLDER (*.json, *.vp), sorted, at most 64.
std::vector<std::string> listUserPresets(const std::string& folder);
// Saves `tf` as FOLDER/NAME.json (volray's TF JSON) and returns the path; the name must be
// 1 to 64 letters, digits, '-', '_' or ' ' (Error otherwise).
std::string saveUserPreset(const std::string& folder, const std::string& name,
                           const TransferFunction& tf);

// The last volumes and scenes opened, newest first.
class RecentFiles {
 public:
  static constexpr std::size_t kLimit = 10;

  // Reads the list at `file`; a missing or unreadable file is an empty list (a warning in
  // `problem`), entries that are not strings are dropped, at most kLimit are kept.
  static RecentFiles load(const std::string& file, std::string* problem = nullptr);
  // The file the viewer uses: from XDG_CONFIG_HOME when it is an absolute path, else
  // HOME; empty when neither is set (the list then lives only in memory).
  static std::string defaultFile();

  // `path` becomes the newest entry (made absolute; an older copy is dropped).
  void add(const std::string& path);
  // Writes the list to `file` (its folder made), through a temporary; throws Error.
  void save(const std::string& file) const;
  const std::vector<std::string>& paths() const { return paths_; }

 private:
  std::vector<std::string> paths_;
};

}  // namespace volray::view
