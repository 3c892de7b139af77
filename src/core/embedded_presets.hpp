// The preset files of data/presets, embedded at build time (tools/dev/embed_files.cmake).
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace volray {
// Keyed by path relative to data/, e.g. "presets/ct-bone.json".
const std::map<std::string, std::string_view>& embeddedPresets();
}  // namespace volray
