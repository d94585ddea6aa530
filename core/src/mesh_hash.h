#pragma once
// Private: hashing for the mesh welder and edge counter (open addressing / bucket chains over
// power-of-two tables; the tables hold indices, callers keep the keys).
#include <cstddef>
#include <cstdint>

namespace basso::mesh_detail {

// splitmix64 finaliser: a well-mixed 64-bit hash of a 64-bit key.
inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

// The smallest power of two >= 2 n (at least 16): a table size with load factor <= 0.5.
inline std::size_t table_size_for(std::size_t n) {
  std::size_t s = 16;
  while (s < 2 * n) s <<= 1;
  return s;
}

}  // namespace basso::mesh_detail
