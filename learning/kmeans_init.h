// Seeded k-means++ (Arthur and Vassilvitskii 2007) followed by a few Lloyd iterations: the start of
// EM for Gaussian mixtures. Deterministic for a given seed (std::mt19937_64, our own mapping of
// its integers to [0, 1), so the result does not depend on the standard library's distributions).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace handsim::learning {

struct KMeansResult {
  Eigen::MatrixXd centers;  ///< one center per column (dimension x clusters), data units
  std::vector<int> labels;  ///< nearest center of each sample
};

/// `samples`: one sample per row (any units; distances are Euclidean in them, so give comparable
/// units or scale first). `clusters` >= 1 and <= the number of samples; `lloyd_iterations` >= 0.
KMeansResult KMeansPlusPlus(const Eigen::Ref<const Eigen::MatrixXd>& samples, int clusters,
                            std::uint64_t seed, int lloyd_iterations = 10);

/// A uniform double in [0, 1) from 53 bits of a 64-bit generator output.
double UnitInterval(std::uint64_t random_bits);

}  // namespace handsim::learning
