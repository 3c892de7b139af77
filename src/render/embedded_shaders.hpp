// The files of shaders/, embedded at build time (tools/dev/embed_files.cmake).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace volray {
// Keyed by path relative to shaders/, e.g. "lib/classify.glsl".
const std::map<std::string, std::string_view>& embeddedShaders();

// One file's text, or nothing: the ShaderFiles lookup that assembleShader takes.
inline std::optional<std::string_view> embeddedShaderFile(const std::string& path) {
  auto it = embeddedShaders().find(path);
  if (it == embeddedShaders().end()) return std::nullopt;
  return it->second;
}
}  // namespace volray
