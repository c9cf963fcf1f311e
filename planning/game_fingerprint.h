// GameFingerprint: a stable 64-bit hash of a Markov game, so that a file made
// for one game (a policy CSV) can tell when it is read against another.
//
// What it covers (FNV-1a 64 over the bytes below, each integer as 8 bytes,
// little endian, in this order):
//  - the tag "hush-game-1" (a change of what is hashed changes the tag);
//  - the number of agents; per agent its local state and action counts and,
//    for every (state, action) in index order, its successors sorted by
//    state: the successor count, then each successor state and probability,
//    the probability rounded to 12 decimal places (llround(p * 1e12), so a
//    last-bit difference between compilers does not matter);
//  - the initial local state of each agent;
//  - the joint state count, then per joint state its target flag and its
//    avoid cause (AvoidCause: none, collision, water), i.e. the target set
//    and the avoid set with the collision rule's states in it;
//  - the bytes "swaps-collide" when swaps are collisions of the transitions
//    (MarkovGame::swaps_collide; nothing otherwise).
// Not covered: anything outside the game (cell geometry, names, the world
// file's text), so two worlds with the same game share a fingerprint.
#pragma once

#include <cstdint>
#include <string>

#include "planning/markov_game.h"

namespace hush {

// The fingerprint of `game` as described above; the same on every machine
// and build for the same game.
std::uint64_t GameFingerprint(const MarkovGame& game);

// The fingerprint as text: "fnv1a64:" and 16 lowercase hex digits.
std::string FingerprintText(std::uint64_t fingerprint);

}  // namespace hush
