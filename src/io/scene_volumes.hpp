// The volumes a scene names after its first (CONTRACT §12), read for the commands and the
// Python module alike.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/volume_reader.hpp"

namespace volray {

// "0", "1", ... (an index) or "magnitude"; `where` names the flag or field that gave it.
ComponentChoice parseComponentChoice(const std::string& text, const std::string& where);

// Volumes already read, by path, component and time point ("PATH|COMPONENT|FRAME"), or by
// path alone for volumes that were never files (the Python module's arrays).
using LayerVolumes = std::map<std::string, std::shared_ptr<const Volume>>;

// The volumes after the first, in scene.layers' order, each read with its entry's
// component and time point; with `cache`, each read once across calls. `read` is called
// with each volume read now (the commands print its warnings).
std::vector<std::shared_ptr<const Volume>> readLayers(
    const Scene& scene, LayerVolumes* cache = nullptr,
    const std::function<void(const std::string& path, const Volume&)>& read = {});

}  // namespace volray
