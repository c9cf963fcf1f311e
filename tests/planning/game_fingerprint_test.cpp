// GameFingerprint: equal for equal games (whatever the order of a row's
// successors or a last-bit difference in a probability), different when any
// covered part differs: transitions, initial state, target set, avoid set.
#include "planning/game_fingerprint.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/fixture.h"

namespace hush {
namespace {

// One agent-local MDP: 2 states, 2 actions; action 0 of state 0 moves to 1
// with probability `p`, else stays; everything else stays. `reversed` lists
// the successors of that row in the other order.
LocalMdp Chain(double p, bool reversed = false) {
  std::vector<Successor> moving = {{0, 1.0 - p}, {1, p}};
  if (reversed) std::swap(moving[0], moving[1]);
  return LocalMdp(2, 2, {moving, {{0, 1.0}}, {{1, 1.0}}, {{1, 1.0}}});
}

// Two such agents; target: both in state 1; optionally the joint state (1, 1)
// from agent 0 in 1 and agent 1 in 0 as a collision.
MarkovGame TwoChains(const LocalMdp& chain, std::vector<int> initial = {0, 0}, bool avoid = false) {
  std::vector<std::uint8_t> target(4, 0);
  target[3] = 1;
  std::vector<AvoidCause> causes(4, AvoidCause::kNone);
  if (avoid) causes[2] = AvoidCause::kCollision;
  return MarkovGame({chain, chain}, std::move(initial), target, causes);
}

TEST(GameFingerprint, EqualGamesShareIt) {
  EXPECT_EQ(GameFingerprint(TwoChains(Chain(0.3))), GameFingerprint(TwoChains(Chain(0.3))));
  EXPECT_EQ(GameFingerprint(TwoChains(Chain(0.3))),
            GameFingerprint(TwoChains(Chain(0.3, /*reversed=*/true))));
  // Below the rounding of 12 decimal places.
  EXPECT_EQ(GameFingerprint(TwoChains(Chain(0.3))), GameFingerprint(TwoChains(Chain(0.3 + 1e-15))));
}

TEST(GameFingerprint, EveryCoveredPartChangesIt) {
  const std::uint64_t base = GameFingerprint(TwoChains(Chain(0.3)));
  EXPECT_NE(GameFingerprint(TwoChains(Chain(0.3 + 1e-9))), base) << "a transition probability";
  EXPECT_NE(GameFingerprint(TwoChains(Chain(0.3), {1, 0})), base) << "the initial state";
  EXPECT_NE(GameFingerprint(TwoChains(Chain(0.3), {0, 0}, true)), base) << "the avoid set";
  std::vector<std::uint8_t> target(4, 0);
  target[1] = 1;
  const MarkovGame other_target({Chain(0.3), Chain(0.3)}, {0, 0}, target,
                                std::vector<AvoidCause>(4, AvoidCause::kNone));
  EXPECT_NE(GameFingerprint(other_target), base) << "the target set";
  EXPECT_NE(GameFingerprint(TwoChains(Chain(0.3)).WithSwapCollisions()), base) << "swaps colliding";
}

TEST(GameFingerprint, ShippedWorldsDifferBySlipAndCollisionRule) {
  const GridAbstraction paper = testing::LoadAbstraction("paper_two_agent");
  EXPECT_EQ(GameFingerprint(paper.game),
            GameFingerprint(testing::LoadAbstraction("paper_two_agent").game));
  EXPECT_NE(GameFingerprint(paper.game),
            GameFingerprint(testing::LoadAbstraction("paper_two_agent", 0.1).game));
  WorldSpec adjacent = LoadWorld(testing::WorldPath("paper_two_agent"));
  adjacent.grid.collision = CollisionSetting::kAdjacent;
  EXPECT_NE(GameFingerprint(paper.game), GameFingerprint(BuildGridAbstraction(adjacent).game));
  EXPECT_NE(GameFingerprint(paper.game),
            GameFingerprint(testing::LoadAbstraction("long_valley").game));
}

TEST(FingerprintText, SixteenHexDigits) {
  EXPECT_EQ(FingerprintText(0x1f), "fnv1a64:000000000000001f");
  const std::string text = FingerprintText(GameFingerprint(TwoChains(Chain(0.5))));
  ASSERT_EQ(text.size(), 24u) << text;
  EXPECT_EQ(text.substr(0, 8), "fnv1a64:") << text;
  EXPECT_EQ(text.find_first_not_of("0123456789abcdef", 8), std::string::npos) << text;
}

}  // namespace
}  // namespace hush
