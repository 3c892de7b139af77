#include "app/view/input_replay.hpp"

#include <gtest/gtest.h>

namespace volray::view {
namespace {

using Kind = InputReplay::Kind;
constexpr int kLeft = 0, kEnter = 257, kA = 65;

bool isDown(const std::vector<std::pair<int, bool>>& inputs, int code) {
  for (auto [c, down] : inputs)
    if (c == code) return down;
  ADD_FAILURE() << "input " << code << " not in the frame";
  return false;
}

// The viewer's flake on a loaded machine: a click on the TF editor and the move away reach
// it between two frames. The press and the release happen where the click was made.
TEST(InputReplay, AClickAndAMoveBetweenFramesLandWhereTheClickWasMade) {
  InputReplay replay;
  replay.moved(256, 540);
  replay.changed(Kind::button, kLeft, true);
  replay.changed(Kind::button, kLeft, false);
  replay.moved(512, 240);
  auto press = replay.nextFrame();
  ASSERT_TRUE(press);
  EXPECT_EQ(press->x, 256);
  EXPECT_EQ(press->y, 540);
  EXPECT_TRUE(isDown(press->buttons, kLeft));
  auto release = replay.nextFrame();  // the same button twice: the next frame
  ASSERT_TRUE(release);
  EXPECT_EQ(release->x, 256);
  EXPECT_FALSE(isDown(release->buttons, kLeft));
  EXPECT_FALSE(replay.pending());
  EXPECT_FALSE(replay.nextFrame());  // then the live state (the pointer at 512, 240)
}

TEST(InputReplay, ADragBetweenFramesPressesAtItsStartAndReleasesAtItsEnd) {
  InputReplay replay;
  replay.moved(10, 20);
  replay.changed(Kind::button, kLeft, true);
  replay.moved(90, 20);
  replay.changed(Kind::button, kLeft, false);
  auto press = replay.nextFrame(), release = replay.nextFrame();
  ASSERT_TRUE(press && release);
  EXPECT_EQ(press->x, 10);
  EXPECT_TRUE(isDown(press->buttons, kLeft));
  EXPECT_EQ(release->x, 90);
  EXPECT_FALSE(isDown(release->buttons, kLeft));
}

// Enter pressed and released between two frames (typing a path and pressing Enter while a
// full-quality frame renders) is seen down for a frame, then up.
TEST(InputReplay, AKeyPressedAndReleasedBetweenFramesIsSeenDownForOneFrame) {
  InputReplay replay;
  replay.changed(Kind::key, kA, true);
  replay.changed(Kind::key, kA, false);
  replay.changed(Kind::key, kEnter, true);
  replay.changed(Kind::key, kEnter, false);
  auto first = replay.nextFrame();
  ASSERT_TRUE(first);
  EXPECT_TRUE(isDown(first->keys, kA));
  auto second = replay.nextFrame();  // A up and Enter down: different keys, one frame
  ASSERT_TRUE(second);
  EXPECT_FALSE(isDown(second->keys, kA));
  EXPECT_TRUE(isDown(second->keys, kEnter));
  auto third = replay.nextFrame();
  ASSERT_TRUE(third);
  EXPECT_FALSE(isDown(third->keys, kEnter));
  EXPECT_TRUE(third->buttons.empty());
  EXPECT_FALSE(replay.nextFrame());
}

TEST(InputReplay, AStalledQueueIsDroppedAtItsLimit) {
  InputReplay replay;
  for (std::size_t i = 0; i < InputReplay::kLimit; ++i)
    replay.changed(Kind::key, kA, i % 2 == 0);
  EXPECT_TRUE(replay.pending());
  replay.changed(Kind::key, kA, true);
  EXPECT_FALSE(replay.pending());
  EXPECT_FALSE(replay.nextFrame());
}

}  // namespace
}  // namespace volray::view
