// The viewer's recent files: the last volumes and scenes opened, newest first, kept in
// $XDG_CONFIG_HOME/volray/recent.json (else ~/.config/volray/recent.json). Plain C++.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace volray::view {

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
