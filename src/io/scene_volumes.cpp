#include "io/scene_volumes.hpp"

#include <charconv>

#include "core/error.hpp"

namespace volray {

ComponentChoice parseComponentChoice(const std::string& text, const std::string& where) {
  if (text == "magnitude") return ComponentChoice::length();
  int index = -1;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), index);
  if (ec != std::errc() || end != text.data() + text.size() || index < 0)
    throw Error(where, "\"" + text + "\" is not a component index or magnitude");
  return index;
}

std::vector<std::shared_ptr<const Volume>> readLayers(
    const Scene& scene, LayerVolumes* cache,
    const std::function<void(const std::string& path, const Volume&)>& read) {
  std::vector<std::shared_ptr<const Volume>> layers;
  for (const SceneLayer& l : scene.layers) {
    std::string key =
        l.volume + "|" + l.component.value_or("") + "|" + std::to_string(l.frame.value_or(-1));
    if (cache && (cache->count(key) || cache->count(l.volume))) {
      layers.push_back(cache->count(key) ? cache->at(key) : cache->at(l.volume));
      continue;
    }
    VolumeLoadOptions own;  // the entry's component and time point
    if (l.component) own.component = parseComponentChoice(*l.component, l.volume + ": component");
    own.frame = l.frame;
    auto volume = std::make_shared<const Volume>(readVolume(l.volume, own));
    if (read) read(l.volume, *volume);
    layers.push_back(volume);
    if (cache) (*cache)[key] = volume;
  }
  return layers;
}

}  // namespace volray
