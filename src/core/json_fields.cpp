#include "core/json_fields.hpp"

#include <climits>
#include <cmath>
#include <cstdint>

namespace volray {

Json parseJson(const std::string& text, const std::string& source) {
  std::string what;
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    what = e.what();
  }
  if (auto tag = what.find("] "); what.rfind("[json.exception", 0) == 0 && tag != what.npos)
    what.erase(0, tag + 2);
  if (what.rfind("parse error ", 0) == 0) what.erase(0, 12);
  // "at line 1, column 41: syntax error while parsing value - unexpected end of input"
  if (auto dash = what.find(" - "); dash != what.npos)
    if (auto colon = what.find(": "); colon != what.npos && colon < dash)
      what.erase(colon + 2, dash + 3 - (colon + 2));
  throw Error(source,
              "not valid JSON" + std::string(what.rfind("at ", 0) == 0 ? " " : ": ") + what);
}

std::string typeName(const Json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

JsonFields::JsonFields(const Json& object, std::string source, std::string pointer,
                       const FieldOrigins* origins)
    : object_(object), source_(std::move(source)), pointer_(std::move(pointer)), origins_(origins) {
  if (!object_.is_object())
    throw Error(source_ + ": " + (pointer_.empty() ? "/" : pointer_),
                "expected an object, found " + typeName(object_));
}

void JsonFields::fail(const char* key, const std::string& what) const {
  std::string path = pathOf(key);
  if (origins_) {
    // The field itself, or the object a patch set as a whole (--clip-plane sets
    // /render/clip_plane, whose /normal may be what is wrong).
    for (std::string p = path; !p.empty(); p = p.substr(0, p.rfind('/'))) {
      auto it = origins_->find(p);
      if (it != origins_->end()) throw Error(it->second + " (" + path + ")", what);
    }
  }
  throw Error(source_ + ": " + path, what);
}

const Json* JsonFields::take(const char* key) {
  read_.insert(key);
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

std::optional<double> JsonFields::number(const char* key) {
  const Json* j = take(key);
  if (!j) return std::nullopt;
  if (!j->is_number()) fail(key, "expected a number, found " + typeName(*j));
  double v = j->get<double>();
  if (!std::isfinite(v)) fail(key, "expected a finite number");
  return v;
}

std::optional<int> JsonFields::integer(const char* key) {
  const Json* j = take(key);
  if (!j) return std::nullopt;
  if (!j->is_number_integer()) fail(key, "expected an integer, found " + typeName(*j));
  // get<int> would wrap 10000000000 to 1410065408.
  if (j->is_number_unsigned()
          ? j->get<std::uint64_t>() > std::uint64_t(INT_MAX)
          : (j->get<std::int64_t>() > INT_MAX || j->get<std::int64_t>() < INT_MIN))
    fail(key, j->dump() + " is out of range (at most " + std::to_string(INT_MAX) + ")");
  return j->get<int>();
}

std::optional<bool> JsonFields::boolean(const char* key) {
  const Json* j = take(key);
  if (!j) return std::nullopt;
  if (!j->is_boolean()) fail(key, "expected true or false, found " + typeName(*j));
  return j->get<bool>();
}

std::optional<std::string> JsonFields::string(const char* key) {
  const Json* j = take(key);
  if (!j) return std::nullopt;
  if (!j->is_string()) fail(key, "expected a string, found " + typeName(*j));
  return j->get<std::string>();
}

std::optional<std::string> JsonFields::choice(const char* key,
                                              const std::vector<std::string>& choices) {
  auto s = string(key);
  if (!s) return s;
  for (const auto& c : choices)
    if (*s == c) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  fail(key, "\"" + *s + "\" is not one of " + list);
}

std::optional<std::vector<double>> JsonFields::numbers(const char* key, std::size_t n) {
  const Json* j = take(key);
  if (!j) return std::nullopt;
  if (!j->is_array() || j->size() != n)
    fail(key, "expected an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const auto& e : *j) {
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      fail(key, "expected an array of " + std::to_string(n) + " finite numbers");
    out.push_back(e.get<double>());
  }
  return out;
}

std::optional<JsonFields> JsonFields::object(const char* key) {
  const Json* j = take(key);
  if (!j) return std::nullopt;
  if (!j->is_object()) fail(key, "expected an object, found " + typeName(*j));
  return JsonFields(*j, source_, pathOf(key), origins_);
}

void JsonFields::finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it)
    if (!read_.count(it.key())) fail(it.key().c_str(), "unknown field");
}

}  // namespace volray
