// RandomStream: hush's one random-number generator, SplitMix64 (Steele, Lea,
// Flood 2014). Every random quantity in hush comes from a stream named by a
// (seed, index) pair, so that a Monte Carlo episode, a CCP start or a robot's
// disturbances draw the same numbers whatever the thread count.
//
// Header-only and below every other module: planning/ and sim/ both use it.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace hush {

class RandomStream {
 public:
  // A stream continuing from a raw SplitMix64 state.
  explicit constexpr RandomStream(std::uint64_t state) : state_(state) {}

  // The stream of item `index` (an episode, a start, a robot) under `seed`:
  // both are mixed, so neighbouring seeds and indices give unrelated streams.
  static constexpr RandomStream For(std::uint64_t seed, std::uint64_t index) {
    RandomStream mix(seed ^ 0x6a09e667f3bcc909ULL);
    RandomStream item(index ^ mix.Next());
    return RandomStream(item.Next());
  }

  // The next 64 random bits.
  constexpr std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  // Uniform on [0, 1), 53 random bits.
  constexpr double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  // Uniform integer on [0, n), n > 0.
  constexpr int Below(int n) { return static_cast<int>(Uniform() * n); }

  // True with probability p.
  constexpr bool Bernoulli(double p) { return Uniform() < p; }

  // Standard normal (Box-Muller; one draw per call, two uniforms used).
  double Normal() {
    const double u = 1.0 - Uniform();  // (0, 1]
    const double v = Uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

  constexpr std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

}  // namespace hush
