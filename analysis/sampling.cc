#include "analysis/sampling.h"

#include <algorithm>
#include <cmath>

namespace handsim::batch {

std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double UniformOpen(std::uint64_t seed, std::uint64_t run, std::uint64_t parameter,
                   std::uint64_t stream) {
  // Chained mixing, so that neighbouring ids or seeds give unrelated streams.
  std::uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ run);
  h = SplitMix64(h ^ (parameter << 8 | stream));
  // 53 random bits, centred in their interval: never exactly 0 or 1, so log() is safe.
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
}

double SampleValue(const SampledParameter& p, std::uint64_t seed, std::uint64_t run, int index) {
  const auto param = static_cast<std::uint64_t>(index);
  const double u = UniformOpen(seed, run, param, 0);
  switch (p.distribution) {
    case Distribution::kUniform:
      return std::clamp(p.a + (p.b - p.a) * u, p.a, p.b);
    case Distribution::kLogUniform: {
      const double la = std::log(p.a), lb = std::log(p.b);
      // The clamp only guards against exp(log(max)) rounding one ulp above max.
      return std::clamp(std::exp(la + (lb - la) * u), p.a, p.b);
    }
    case Distribution::kNormal: {
      const double u2 = UniformOpen(seed, run, param, 1);  // Box-Muller
      return p.a + p.b * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * u2);
    }
  }
  return 0;
}

std::vector<double> RunValues(const BatchSpec& spec, long long run) {
  std::vector<double> values(spec.grid.size() + spec.sampled.size());
  long long point = run / spec.samples;
  // The last grid key varies fastest, as in nested loops written in the spec's order.
  for (int g = static_cast<int>(spec.grid.size()) - 1; g >= 0; --g) {
    const auto n = static_cast<long long>(spec.grid[g].values.size());
    values[g] = spec.grid[g].values[point % n];
    point /= n;
  }
  for (std::size_t s = 0; s < spec.sampled.size(); ++s)
    values[spec.grid.size() + s] = SampleValue(
        spec.sampled[s], spec.seed, static_cast<std::uint64_t>(run), static_cast<int>(s));
  return values;
}

}  // namespace handsim::batch
