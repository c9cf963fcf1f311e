#include "planning/game_fingerprint.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

namespace hush {
namespace {

// FNV-1a 64 over bytes fed in order.
class Fnv1a64 {
 public:
  void Bytes(std::string_view bytes) {
    for (const char c : bytes) {
      hash_ ^= static_cast<unsigned char>(c);
      hash_ *= kPrime;
    }
  }
  // An integer as 8 bytes, little endian whatever the machine.
  void Integer(std::int64_t value) {
    const auto bits = static_cast<std::uint64_t>(value);
    for (int k = 0; k < 8; ++k) {
      hash_ ^= (bits >> (8 * k)) & 0xffu;
      hash_ *= kPrime;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t hash_ = 14695981039346656037ull;
};

// A probability rounded to 12 decimal places, as an integer.
std::int64_t Rounded(double probability) { return std::llround(probability * 1e12); }

// One local MDP: its sizes and every (state, action)'s successors by state.
void HashLocalMdp(const LocalMdp& mdp, Fnv1a64& hash) {
  hash.Integer(mdp.num_states());
  hash.Integer(mdp.num_actions());
  std::vector<Successor> row;
  for (int s = 0; s < mdp.num_states(); ++s) {
    for (int a = 0; a < mdp.num_actions(); ++a) {
      const auto successors = mdp.Successors(s, a);
      row.assign(successors.begin(), successors.end());
      std::sort(row.begin(), row.end(),
                [](const Successor& x, const Successor& y) { return x.state < y.state; });
      hash.Integer(std::ssize(row));
      for (const Successor& next : row) {
        hash.Integer(next.state);
        hash.Integer(Rounded(next.probability));
      }
    }
  }
}

}  // namespace

std::uint64_t GameFingerprint(const MarkovGame& game) {
  Fnv1a64 hash;
  hash.Bytes("hush-game-1");
  // The agents' local transition tables.
  hash.Integer(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) HashLocalMdp(game.agent(i), hash);
  // The initial state.
  for (const int local : game.initial_local_states()) hash.Integer(local);
  // The target and avoid sets, per joint state.
  hash.Integer(game.num_joint_states());
  for (int s = 0; s < game.num_joint_states(); ++s) {
    hash.Integer(game.IsTarget(s) ? 1 : 0);
    hash.Integer(static_cast<int>(game.avoid_cause(s)));
  }
  // A rule of transitions, not of joint states: swaps collide. Hashed only
  // when on, so games without it keep the fingerprint of earlier files.
  if (game.swaps_collide()) hash.Bytes("swaps-collide");
  return hash.value();
}

std::string FingerprintText(std::uint64_t fingerprint) {
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(fingerprint));
  return text;
}

}  // namespace hush
