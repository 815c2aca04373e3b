#pragma once
/// \file
/// Explicitly seeded random streams. No vigil code draws from an unseeded source: every run is a
/// function of (scenario, seed). Independent streams (one per Monte Carlo run, one per intruder,
/// ...) are derived with SplitMix64 so that run k of a sweep is reproducible on its own.

#include <cstdint>
#include <random>

namespace vigil {

/// The generator used everywhere. Its sequence is fixed by the C++ standard; the distributions of
/// <random> are implementation-defined, so recordings compare equal on one standard library.
using Rng = std::mt19937_64;

/// SplitMix64 finaliser: a bijective mix of 64 bits.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Seed of stream `stream` derived from a master seed; distinct streams are decorrelated.
constexpr std::uint64_t DeriveSeed(std::uint64_t master, std::uint64_t stream) {
  return Mix64(Mix64(master) ^ Mix64(stream + 0x632be59bd9b4e019ULL));
}

/// A generator for stream `stream` of master seed `master`.
inline Rng MakeRng(std::uint64_t master, std::uint64_t stream = 0) {
  return Rng(DeriveSeed(master, stream));
}

/// Uniform double in [0, 1) with 53 random bits, identical on every platform (unlike
/// std::uniform_real_distribution, whose algorithm the standard leaves open).
inline double Uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace vigil
