#include "app/view/input_replay.hpp"

#include <set>

namespace volray::view {

void InputReplay::changed(Kind kind, int code, bool down) {
  if (queue_.size() >= kLimit) {
    queue_.clear();
    replayed_.clear();
    return;
  }
  queue_.push_back({kind, code, down, x_, y_});
}

std::optional<InputReplay::FrameInput> InputReplay::nextFrame() {
  if (queue_.empty()) {
    replayed_.clear();  // the live state has caught up with the replay
    return std::nullopt;
  }
  FrameInput frame;
  frame.x = queue_.front().x, frame.y = queue_.front().y;
  std::set<std::pair<Kind, int>> changedHere;
  while (!queue_.empty()) {  // bounded: each turn pops one
    const Transition& t = queue_.front();
    auto input = std::make_pair(t.kind, t.code);
    bool movedSince = t.x != frame.x || t.y != frame.y;
    if (changedHere.count(input) || (t.kind == Kind::button && movedSince)) break;
    changedHere.insert(input);
    replayed_[input] = t.down;
    queue_.pop_front();
  }
  for (const auto& [input, down] : replayed_)
    (input.first == Kind::button ? frame.buttons : frame.keys).emplace_back(input.second, down);
  return frame;
}

}  // namespace volray::view
