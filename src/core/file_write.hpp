// Nothing half-written: a file is written under a temporary name beside its target
// (".part-NAME", keeping the extension for writers that pick a format by it) and renamed
// into place only when the write succeeded; on failure the temporary file is removed.
#pragma once

#include <functional>
#include <string>

namespace volray {

// `write` writes the file at the path it is given and throws Error when it cannot.
void writeThroughTemporary(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write);

}  // namespace volray
