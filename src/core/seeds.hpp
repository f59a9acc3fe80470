#pragma once
/// Seed streams: every seeded draw in graspcell (texture noise, bag folds,
/// projector dots, image noise, generated scenes, cross-validation folds)
/// derives its seed from the scene's or experiment's seed through these, so a
/// run is reproducible from its inputs whatever the thread count.
#include <cstdint>
#include <string_view>

namespace graspcell {

/// splitmix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer; nearby
/// inputs give unrelated outputs.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The seed of stream `b` of seed `a`: splitmix64(splitmix64(a) ^ b).
/// Distinct (a, b) give unrelated streams.
constexpr std::uint64_t derive_seed(std::uint64_t a, std::uint64_t b) { return splitmix64(splitmix64(a) ^ b); }

/// 64-bit FNV-1a of a text (a scene id): a seed stream named by the text,
/// stable across runs, machines and standard libraries.
constexpr std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

}  // namespace graspcell
