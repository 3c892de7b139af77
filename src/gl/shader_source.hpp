// Assembles a GLSL shader from files: `#include "lib/x.glsl"` lines are replaced by the
// file (each file once), the feature defines go right after `#version`, and `#line`
// directives number every file so compile errors map back to "lib/classify.glsl:42".
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gl/objects.hpp"

namespace volray {

using Defines = std::vector<std::pair<std::string, std::string>>;
// Returns a file's text by its path relative to the shader folder, or nothing.
using ShaderFiles = std::function<std::optional<std::string_view>(const std::string&)>;

struct ShaderSource {
  std::string text;
  std::vector<std::string> files;  // files[n] is GLSL source-string number n
};

ShaderSource assembleShader(const std::string& entry, const Defines& defines,
                            const ShaderFiles& files);
// Rewrites "0:42(7): error: ..." (Mesa) and "0(42) : error ..." (NVIDIA) log lines as
// "lib/classify.glsl:42: error: ...".
std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files);

// Compiles one stage; throws Error with the mapped log.
gl::Shader compileShader(GLenum stage, const ShaderSource& source);
// Compiles and links; throws Error with the mapped log.
gl::Program compileProgram(const ShaderSource& vertex, const ShaderSource& fragment);
gl::Program compileComputeProgram(const ShaderSource& compute);

}  // namespace volray
