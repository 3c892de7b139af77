// Strict reading of a JSON object: every field is read by name with its type checked, and
// whatever was not read is an error. Errors name the file and the JSON pointer of the
// field, e.g. "scene.json: /render/blend: ...".
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/error.hpp"

namespace volray {

using Json = nlohmann::json;

// `text` parsed, or Error(source, "not valid JSON at line 3, column 7: unexpected end of
// input; expected '}'"): the parser's message without its "[json.exception.parse_error.101]"
// tag (or a number it cannot hold: "not valid JSON: number overflow parsing '1e400'").
Json parseJson(const std::string& text, const std::string& source);

// Who set a field, by its JSON pointer, when it was not the file: "--step", "--sweep step".
// Errors in such a field name that origin instead of the file.
using FieldOrigins = std::map<std::string, std::string>;

class JsonFields {
 public:
  // `source` is the file (for errors), `pointer` where `object` sits in it ("" for the root).
  JsonFields(const Json& object, std::string source, std::string pointer,
             const FieldOrigins* origins = nullptr);

  std::string pathOf(const char* key) const { return pointer_ + "/" + key; }
  [[noreturn]] void fail(const char* key, const std::string& what) const;

  // Marks key as read and returns its value (nullptr when absent).
  const Json* take(const char* key);
  std::optional<double> number(const char* key);
  std::optional<int> integer(const char* key);
  std::optional<bool> boolean(const char* key);
  std::optional<std::string> string(const char* key);
  // A string that must be one of `choices`.
  std::optional<std::string> choice(const char* key, const std::vector<std::string>& choices);
  // A name from the enum's table (core/enum_names.hpp).
  template <NamedEnum E>
  std::optional<E> enumeration(const char* key) {
    auto s = choice(key, enumNameList<E>());
    if (!s) return std::nullopt;
    return enumFromName<E>(*s);
  }
  // An array of exactly `n` numbers.
  std::optional<std::vector<double>> numbers(const char* key, std::size_t n);
  // An array of three numbers (a point or a direction).
  std::optional<glm::dvec3> vec3(const char* key) {
    auto v = numbers(key, 3);
    if (!v) return std::nullopt;
    return glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
  }
  // A nested object, read with the same rules.
  std::optional<JsonFields> object(const char* key);

  // Throws for the first field that was never read.
  void finish() const;

  const std::string& source() const { return source_; }
  const std::string& pointer() const { return pointer_; }
  const FieldOrigins* origins() const { return origins_; }

 private:
  const Json& object_;
  std::string source_, pointer_;
  std::set<std::string> read_;
  const FieldOrigins* origins_ = nullptr;
};

std::string typeName(const Json& j);

// [x, y, z], as JsonFields::vec3 reads it.
inline Json vec3Json(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

}  // namespace volray
