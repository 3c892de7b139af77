// Layers (CONTRACT §12) built in the tests from a volume and a TF.
#pragma once

#include <memory>

#include "core/layers.hpp"

namespace volray::test {

inline std::shared_ptr<const Volume> shared(Volume v) {
  return std::make_shared<const Volume>(std::move(v));
}

inline FrameLayer intensityLayer(std::shared_ptr<const Volume> v, TransferFunction tf) {
  FrameLayer l;
  l.volume = std::move(v);
  l.tf = std::move(tf);
  l.source = "intensity layer";
  return l;
}

}  // namespace volray::test
