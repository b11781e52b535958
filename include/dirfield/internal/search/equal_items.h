// Internal: items that repeat exactly (points at one position, exemplar windows that recur), grouped by
// open addressing on a hash. The kd-trees keep only a few of each: CGAL's sliding midpoint cannot split
// equal points and peels them off one at a time, a recursion as deep as their number.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_EQUAL_ITEMS_H
#define DIRFIELD_INTERNAL_EQUAL_ITEMS_H

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace dirfield {
namespace internal {

/// A 64-bit hash (FNV-1a's, on whole words) of the `n` words of type `Word` (unsigned, 4 or 8 bytes) that
/// `data` holds, read by their bits: equal bits, equal hash.
template <class Word>
std::uint64_t hash_words(const void* data, std::size_t n) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i != n; ++i) {
    Word word;
    std::memcpy(&word, bytes + i * sizeof word, sizeof word);
    h = (h ^ std::uint64_t(word)) * 0x100000001b3ull;
  }
  return h;
}

/// Slot of a hash in a table of 2^bits slots: its high bits, mixed once more (FNV-1a's low bits are weak).
inline std::size_t hash_slot(std::uint64_t h, int bits) { return std::size_t((h * 0x9e3779b97f4a7c15ull) >> (64 - bits)); }

/// Per item i < n, the first item j <= i with equal(j, i); `hash(i)` must agree for equal items.
template <class Hash, class Equal>
std::vector<std::uint32_t> first_equal_items(std::size_t n, const Hash& hash, const Equal& equal) {
  constexpr std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();
  int bits = 4;
  while ((std::size_t(1) << bits) < 2 * n) ++bits;  // at most half full
  const std::size_t mask = (std::size_t(1) << bits) - 1;
  std::vector<std::uint32_t> slot(mask + 1, empty), first(n);
  for (std::uint32_t i = 0; i != n; ++i) {
    std::size_t s = hash_slot(hash(i), bits);
    while (slot[s] != empty && !equal(slot[s], i)) s = (s + 1) & mask;
    if (slot[s] == empty) slot[s] = i;
    first[i] = slot[s];
  }
  return first;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_EQUAL_ITEMS_H
