// One error type for every boundary (files, scene JSON, shaders, GL): it carries the
// message and where it happened, and is caught once in main, which prints one line.
#pragma once

#include <stdexcept>
#include <string>

namespace volray {

class Error : public std::runtime_error {
 public:
  // where: a file name, "scene.json: /render/blend", "lib/classify.glsl:42", ...
  Error(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what) {}
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace volray
