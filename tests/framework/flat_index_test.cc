// internal::FlatIndex (the diagram's index of subsystem names) against std::unordered_map on the
// same keys: every stored key found with its value, absent keys not found, a repeated key
// refused with the first value kept -- also when every hash collides (the keys then decide) and
// when the table grows from empty.
#include "framework/internal/flat_index.h"

#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

using handsim::internal::FlatIndex;

namespace {

// Keys and the index over them, with a chosen hash (to force collisions).
template <class Hash>
struct Names {
  std::vector<std::string> keys;
  FlatIndex index;
  Hash hash;
  int Insert(const std::string& key) {
    keys.push_back(key);
    const int existing = index.Insert(hash(key), key, static_cast<int>(keys.size()) - 1,
                                      [this](int i) -> const std::string& { return keys[i]; });
    if (existing >= 0) keys.pop_back();
    return existing;
  }
  int Find(const std::string& key) const {
    return index.Find(hash(key), key, [this](int i) -> const std::string& { return keys[i]; });
  }
};

struct ConstantHash {
  std::uint64_t operator()(const std::string&) const { return 42; }
};

template <class Hash>
void CheckAgainstUnorderedMap(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, 3 * count);  // repeats are frequent
  Names<Hash> names;
  std::unordered_map<std::string, int> truth;
  for (int k = 0; k < 2 * count; ++k) {
    const std::string key = "block_" + std::to_string(pick(rng));
    const auto [it, fresh] = truth.emplace(key, static_cast<int>(truth.size()));
    const int existing = names.Insert(key);
    if (fresh)
      CHECK(existing == -1);
    else
      CHECK(existing == it->second);
  }
  CHECK(names.index.size() == truth.size());
  for (const auto& [key, value] : truth) CHECK(names.Find(key) == value);
  for (int k = 0; k < 50; ++k) CHECK(names.Find("absent_" + std::to_string(k)) == -1);
}

}  // namespace

TEST_CASE("FlatIndex finds what std::unordered_map finds, growing from empty") {
  CheckAgainstUnorderedMap<std::hash<std::string>>(5000, 1);
}

TEST_CASE("FlatIndex is exact when every hash collides: the keys decide") {
  CheckAgainstUnorderedMap<ConstantHash>(300, 2);
}

TEST_CASE("FlatIndex holds pointer keys, whose low bits alignment makes equal") {
  // std::hash of a pointer is its address: 64-byte-aligned objects share their 6 low bits.
  struct alignas(64) Object {
    int payload;
  };
  std::vector<Object> objects(4096);
  FlatIndex index(objects.size());
  auto key_of = [&](int i) { return &objects[i]; };
  for (int i = 0; i < static_cast<int>(objects.size()); ++i)
    REQUIRE(index.Insert(std::hash<const Object*>()(&objects[i]), &objects[i], i, key_of) == -1);
  for (int i = 0; i < static_cast<int>(objects.size()); ++i)
    CHECK(index.Find(std::hash<const Object*>()(&objects[i]), &objects[i], key_of) == i);
  const Object outside{};
  CHECK(index.Find(std::hash<const Object*>()(&outside), &outside, key_of) == -1);
}
