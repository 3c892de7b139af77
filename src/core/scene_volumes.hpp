// The scene's volume fields (CONTRACT §6, §12), read and written for Scene (core/scene.cpp):
// the one-volume form's volume and TF, and the "volumes" form's entries. Internal to core.
#pragma once

#include <optional>
#include <string>

#include "core/json_fields.hpp"
#include "core/scene.hpp"

namespace volray {

// "volume": required, not empty, resolved against `baseDir` when relative.
std::string volumePath(JsonFields& f, const std::string& baseDir);
// "transfer_function": a preset name or file, or an inline TF.
void parseTransferFunction(JsonFields& f, std::optional<std::string>& name,
                           std::optional<TransferFunction>& inlineTf, bool& normalized);
// "volumes": the first entry is the volume the others lie over (its box is the scene's).
void parseVolumes(JsonFields& f, Scene& scene, const std::string& baseDir);
// The scene's volume fields as JSON: the one-volume form where it says everything, else
// "volumes".
Json sceneVolumesJson(const Scene& scene);

}  // namespace volray
