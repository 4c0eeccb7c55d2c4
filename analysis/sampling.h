// Which parameter values each run of a batch uses. Grid points are decoded from the run id;
// Monte Carlo draws come from a counter-based hash of (seed, run id, parameter index), so a
// run's values never depend on which thread or rank ran it, nor on what ran before.
#pragma once

#include <cstdint>
#include <vector>

#include "analysis/spec.h"

namespace handsim::batch {

/// splitmix64's output function applied to z + golden ratio: a 64-bit bijective mix.
std::uint64_t SplitMix64(std::uint64_t z);

/// A uniform double in the open interval (0, 1) from (seed, run, parameter, stream).
double UniformOpen(std::uint64_t seed, std::uint64_t run, std::uint64_t parameter,
                   std::uint64_t stream);

/// The draw of `p` for run `run`; `index` is p's position among the sampled parameters.
double SampleValue(const SampledParameter& p, std::uint64_t seed, std::uint64_t run, int index);

/// The value of every parameter column (spec.parameter_paths() order) for run `run`.
std::vector<double> RunValues(const BatchSpec& spec, long long run);

}  // namespace handsim::batch
