// Text with {field} placeholders, as batch's output patterns and annotation labels write
// them: each {…} replaced by what `field` gives for its inside; an unclosed brace, or a
// field it does not know (nullopt), throws naming `where`, `known` saying what is.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "core/error.hpp"

namespace volray {

inline std::string expandPlaceholders(
    const std::string& text, const std::string& where, const std::string& known,
    const std::function<std::optional<std::string>(const std::string&)>& field) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '{') {
      out += text[i];
      continue;
    }
    std::size_t close = text.find('}', i);
    if (close == std::string::npos) throw Error(where, "an unclosed { in \"" + text + "\"");
    std::string name = text.substr(i + 1, close - i - 1);
    auto value = field(name);
    if (!value) throw Error(where, "{" + name + "} is not " + known);
    out += *value;
    i = close;
  }
  return out;
}

}  // namespace volray
