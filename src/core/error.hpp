// One error type for every boundary (files, scene JSON, shaders, GL): it carries the
// message and where it happened, and is caught once in main, which prints one line.
#pragma once

#include <cstdio>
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

// A number in a message as a person reads it: 4 significant digits ("0.0001", "1.2e+06"),
// never six decimals of zero or an integer that overflowed; more where a value the user
// typed must come back whole (an iso value of 99999, not 1e+05).
inline std::string readable(double x, int significant = 4) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", significant, x);
  return text;
}

}  // namespace volray
