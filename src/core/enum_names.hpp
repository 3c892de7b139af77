// One {value, name} table per enum, and everything that needs the names reads it: the
// scene's JSON reader and writer, the command line's help, sweep keys and error messages.
// An enum opts in by declaring, next to itself,
//   inline constexpr EnumName<Blend> kBlendNames[] = {{Blend::composite, "composite"}, ...};
//   constexpr std::span<const EnumName<Blend>> enumNames(Blend) { return kBlendNames; }
// (found by argument-dependent lookup).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace volray {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E>
concept NamedEnum = requires(E e) {
  enumNames(e);
};

template <NamedEnum E>
const char* toString(E value) {
  for (const auto& n : enumNames(E{}))
    if (n.value == value) return n.name;
  return "?";
}

template <NamedEnum E>
std::optional<E> enumFromName(std::string_view name) {
  for (const auto& n : enumNames(E{}))
    if (name == n.name) return n.value;
  return std::nullopt;
}

template <NamedEnum E>
std::vector<std::string> enumNameList() {
  std::vector<std::string> names;
  for (const auto& n : enumNames(E{})) names.emplace_back(n.name);
  return names;
}

// "composite|mip|minip" for help texts and errors.
template <NamedEnum E>
std::string enumChoices(const char* separator = "|") {
  std::string s;
  for (const auto& n : enumNames(E{})) s += (s.empty() ? "" : separator) + std::string(n.name);
  return s;
}

}  // namespace volray
