#include "core/file_write.hpp"

#include <filesystem>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace volray {

void writeThroughTemporary(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write) {
  fs::path target(path);
  fs::path temporary = target.parent_path() / (".part-" + target.filename().string());
  std::error_code ec;
  try {
    write(temporary.string());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw Error(path, "could not move the file into place: " + ec.message());
  }
}

}  // namespace volray
