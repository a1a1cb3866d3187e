// SPDX-License-Identifier: MIT
// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA
// 2014): the project's one random generator. Tiny, seedable, and unlike <random>'s distributions
// the same sequence on every platform and standard library, so a seed plays the same frames
// everywhere: Player::Wander draws with it, the built-in set and the fuzz target use it for the
// same reason.
#pragma once

#include <cstdint>

namespace ctex {

/// Advances `state` and returns the next 64 random bits.
constexpr std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Uniform in [0, 1), from the top 53 bits of the next value.
constexpr double SplitMix64Uniform(std::uint64_t& state) {
  return double(SplitMix64(state) >> 11) * 0x1.0p-53;
}

}  // namespace ctex
