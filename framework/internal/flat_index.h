// FlatIndex: an index from keys to non-negative ints (positions in an array the caller owns),
// kept in one open-addressing table (linear probing, at most half full). Made for diagrams of
// 100k systems and more: an insert or a lookup is one hash and, almost always, one cache line of
// a table of 8 bytes per slot, where a node-based std::unordered_map allocates a node per key and
// misses the cache on it. The keys themselves are not stored: `key_of(value)` returns the key of
// a stored value, and is called only when the 32-bit hashes agree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace handsim::internal {

class FlatIndex {
 public:
  FlatIndex() = default;
  explicit FlatIndex(std::size_t expected) { Reserve(expected); }

  /// Room for `n` keys without growing.
  void Reserve(std::size_t n) {
    std::size_t capacity = 16;
    while (capacity < 2 * n) capacity *= 2;
    if (capacity > slots_.size()) Rehash(capacity);
  }

  std::size_t size() const { return size_; }

  /// Stores key -> value (value >= 0) unless the key is there already; returns -1 if stored,
  /// the existing key's value otherwise.
  template <class Key, class KeyOf>
  int Insert(std::uint64_t hash, const Key& key, int value, KeyOf key_of) {
    if (2 * (size_ + 1) > slots_.size()) Rehash(slots_.empty() ? 16 : 2 * slots_.size());
    const std::uint32_t h = Mix(hash);
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.value < 0) {
        s = {h, value};
        ++size_;
        return -1;
      }
      if (s.hash == h && key_of(s.value) == key) return s.value;
    }
  }

  /// The value stored for key, or -1.
  template <class Key, class KeyOf>
  int Find(std::uint64_t hash, const Key& key, KeyOf key_of) const {
    if (slots_.empty()) return -1;
    const std::uint32_t h = Mix(hash);
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.value < 0) return -1;
      if (s.hash == h && key_of(s.value) == key) return s.value;
    }
  }

 private:
  struct Slot {
    std::uint32_t hash;
    std::int32_t value;  ///< -1: empty
  };

  // Fibonacci hashing: spreads keys whose hashes differ only in their high or low bits
  // (std::hash of a pointer is the address itself, its low bits zero by alignment).
  static std::uint32_t Mix(std::uint64_t hash) {
    return static_cast<std::uint32_t>((hash * 0x9E3779B97F4A7C15ull) >> 32);
  }

  void Rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity, Slot{0, -1});
    old.swap(slots_);
    mask_ = capacity - 1;
    for (const Slot& s : old) {
      if (s.value < 0) continue;
      std::size_t i = s.hash & mask_;
      while (slots_[i].value >= 0) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace handsim::internal
