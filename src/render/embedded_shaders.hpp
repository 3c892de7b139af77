// The files of shaders/, embedded at build time (tools/embed_files.cmake).
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace volray {
// Keyed by path relative to shaders/, e.g. "lib/classify.glsl".
const std::map<std::string, std::string_view>& embeddedShaders();
}  // namespace volray
