// Pointer and key transitions replayed to the panels one frame at a time, each at the
// pointer position where it happened. Plain C++ (no ImGui, no GLFW): the viewer feeds it
// from its GLFW callbacks and writes what a frame gets into ImGui's inputs.
//
// Why: Dear ImGui 1.86 (Debian bookworm's) samples the buttons, the keys and the pointer
// once per frame. A click and a move that reach the viewer between two of its frames (a
// slow full-quality frame, a loaded machine) land where the move ended, and a key pressed
// and released between two frames is never seen. ImGui 1.87 added an input queue that
// "trickles" such events over frames; this is that queue for the viewer's inputs.
#pragma once

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace volray::view {

class InputReplay {
 public:
  enum class Kind { button, key };
  // Past this many waiting transitions (a stalled viewer) the queue is dropped and frames
  // read the live state again.
  static constexpr std::size_t kLimit = 1024;

  // What one frame sees: the pointer where its transitions happened and the replayed
  // state of every input the queue has touched (the live state is ahead of it).
  struct FrameInput {
    float x = 0, y = 0;
    std::vector<std::pair<int, bool>> buttons, keys;  // (code, down)
  };

  // The pointer moved (GLFW's cursor-position callback, window coordinates).
  void moved(float x, float y) { x_ = x, y_ = y; }
  // A button or key went down or up (not a key repeat).
  void changed(Kind kind, int code, bool down);
  bool pending() const { return !queue_.empty(); }
  // The next frame's inputs, taking the transitions it holds off the queue: consecutive
  // ones until an input would change twice or a button event comes from another pointer
  // position. Empty when nothing is queued: the frame reads the live state.
  std::optional<FrameInput> nextFrame();

 private:
  struct Transition {
    Kind kind;
    int code;
    bool down;
    float x, y;
  };
  float x_ = 0, y_ = 0;
  std::deque<Transition> queue_;
  std::map<std::pair<Kind, int>, bool> replayed_;  // each input's state as replayed so far
};

}  // namespace volray::view
