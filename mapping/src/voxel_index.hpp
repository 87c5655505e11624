#pragma once
// Voxel key -> voxel number: open addressing with linear probing (Knuth, TAOCP vol. 3, 6.4, Algorithm L;
// deletion by Algorithm R, so no tombstones slow the searches of a map that keeps changing).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace robicp::mapping {

// A voxel's integer coordinate along one axis: floor(v / cell) in double, clamped to +-2^40 so it stays an
// exact int64.
inline std::int64_t voxel_coordinate(double v, double cell) {
  constexpr double kMax = 1099511627776.0;
  return static_cast<std::int64_t>(std::clamp(std::floor(v / cell), -kMax, kMax));
}

// A voxel's key, 21 bits per axis: +-1e6 voxels, i.e. +-200 km at 0.2 m. Far voxels that share a key share a
// list; searches compute exact distances, so that costs time only.
inline std::int64_t packed_voxel(std::int64_t x, std::int64_t y, std::int64_t z) {
  return ((x & 0x1FFFFF) << 42) | ((y & 0x1FFFFF) << 21) | (z & 0x1FFFFF);
}

class VoxelIndex {
 public:
  VoxelIndex() { rehash(64); }

  // The value of `key`, or -1.
  int find(std::int64_t key) const {
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      if (entries_[i].key == key) return entries_[i].value;
      if (entries_[i].key == kEmpty) return -1;
    }
  }
  // `key` must be absent.
  void insert(std::int64_t key, int value) {
    if (2 * (count_ + 1) > entries_.size()) rehash(2 * entries_.size());  // load factor <= 1/2
    std::size_t i = home(key);
    while (entries_[i].key != kEmpty) i = (i + 1) & mask_;
    entries_[i] = {key, value};
    ++count_;
  }
  // `key` must be present.
  void erase(std::int64_t key) {
    std::size_t i = home(key);
    while (entries_[i].key != key) i = (i + 1) & mask_;
    // Algorithm R: move back every later entry of the run whose home is not between the hole and it.
    for (std::size_t j = i;;) {
      j = (j + 1) & mask_;
      if (entries_[j].key == kEmpty) break;
      const std::size_t h = home(entries_[j].key);
      if (i <= j ? (i < h && h <= j) : (i < h || h <= j)) continue;
      entries_[i] = entries_[j];
      i = j;
    }
    entries_[i].key = kEmpty;
    --count_;
  }

 private:
  static constexpr std::int64_t kEmpty = -1;  // packed keys use 63 bits: never -1
  // splitmix64's finalizer (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014).
  std::size_t home(std::int64_t key) const {
    std::uint64_t z = static_cast<std::uint64_t>(key);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(z ^ (z >> 31)) & mask_;
  }
  struct Entry {
    std::int64_t key;
    int value;
  };
  void rehash(std::size_t capacity) {
    std::vector<Entry> old(capacity, Entry{kEmpty, -1});
    old.swap(entries_);
    mask_ = capacity - 1;
    count_ = 0;
    for (const Entry& e : old)
      if (e.key != kEmpty) insert(e.key, e.value);
  }
  std::vector<Entry> entries_;  // key and value side by side: one cache line per probe
  std::size_t mask_ = 0, count_ = 0;
};

}  // namespace robicp::mapping
