#include "learning/kmeans_init.h"

#include <limits>
#include <random>
#include <string>

#include "learning/validation.h"

namespace handsim::learning {

double UnitInterval(std::uint64_t random_bits) {
  return static_cast<double>(random_bits >> 11) * 0x1.0p-53;
}

KMeansResult KMeansPlusPlus(const Eigen::Ref<const Eigen::MatrixXd>& samples, int clusters,
                            std::uint64_t seed, int lloyd_iterations) {
  constexpr const char* kLearner = "KMeansPlusPlus";
  if (clusters < 1) {
    ThrowInvalidInput(kLearner, "clusters", std::to_string(clusters) + " clusters; need >= 1");
  }
  RequireSampleCount(samples, clusters, kLearner, "samples", "one per cluster");
  RequireFinite(samples, kLearner, "samples");
  const Eigen::Index n = samples.rows();
  const Eigen::Index d = samples.cols();
  const Eigen::MatrixXd points = samples.transpose();  // one sample per column: contiguous
  std::mt19937_64 rng(seed);

  KMeansResult result;
  result.centers.resize(d, clusters);
  result.labels.assign(static_cast<std::size_t>(n), 0);
  // First center uniformly, each next one with probability proportional to the squared distance
  // to the nearest center chosen so far (the k-means++ seeding).
  Eigen::Index first = std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(UnitInterval(rng()) * n));
  result.centers.col(0) = points.col(first);
  Eigen::VectorXd nearest = (points.colwise() - result.centers.col(0)).colwise().squaredNorm();
  for (int c = 1; c < clusters; ++c) {
    const double total = nearest.sum();
    Eigen::Index chosen = n - 1;
    if (total > 0.0) {
      const double target = UnitInterval(rng()) * total;
      double cumulative = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        cumulative += nearest[i];
        if (cumulative > target) {
          chosen = i;
          break;
        }
      }
    } else {  // all samples coincide with the centers: any sample will do
      chosen = std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(UnitInterval(rng()) * n));
    }
    result.centers.col(c) = points.col(chosen);
    nearest = nearest.cwiseMin((points.colwise() - result.centers.col(c)).colwise().squaredNorm().transpose());
  }

  // Lloyd iterations: assign to the nearest center, move each center to its cluster's mean. A
  // cluster left empty keeps its center.
  auto assign = [&]() {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      int best = 0;
      double best_distance = std::numeric_limits<double>::infinity();
      for (int c = 0; c < clusters; ++c) {
        const double distance = (points.col(i) - result.centers.col(c)).squaredNorm();
        if (distance < best_distance) {
          best_distance = distance;
          best = c;
        }
      }
      if (result.labels[static_cast<std::size_t>(i)] != best) changed = true;
      result.labels[static_cast<std::size_t>(i)] = best;
    }
    return changed;
  };
  assign();
  for (int iteration = 0; iteration < lloyd_iterations; ++iteration) {
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(d, clusters);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(clusters);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int label = result.labels[static_cast<std::size_t>(i)];
      sums.col(label) += points.col(i);
      counts[label] += 1.0;
    }
    for (int c = 0; c < clusters; ++c) {
      if (counts[c] > 0.0) result.centers.col(c) = sums.col(c) / counts[c];
    }
    if (!assign()) break;
  }
  return result;
}

}  // namespace handsim::learning
