// Test helpers: seeded samples from known Gaussians and mixtures (the truth the learners are
// checked against).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>
#include <vector>

namespace handsim_test {

struct TrueComponent {
  double weight;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
};

/// n samples (rows); component of sample i drawn with the weights; seeded.
inline Eigen::MatrixXd SampleMixture(const std::vector<TrueComponent>& components, int n,
                                     std::uint64_t seed, std::vector<int>* labels = nullptr) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Eigen::Index d = components[0].mean.size();
  std::vector<Eigen::MatrixXd> factors;
  for (const auto& c : components) factors.push_back(c.covariance.llt().matrixL());
  Eigen::MatrixXd samples(n, d);
  if (labels) labels->assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const double u = uniform(rng);
    std::size_t k = 0;
    double cumulative = components[0].weight;
    while (u > cumulative && k + 1 < components.size()) cumulative += components[++k].weight;
    Eigen::VectorXd z(d);
    for (Eigen::Index j = 0; j < d; ++j) z[j] = normal(rng);
    samples.row(i) = (components[k].mean + factors[k] * z).transpose();
    if (labels) (*labels)[static_cast<std::size_t>(i)] = static_cast<int>(k);
  }
  return samples;
}

inline Eigen::VectorXd Vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

inline Eigen::MatrixXd Mat(int rows, int cols, std::initializer_list<double> row_major) {
  Eigen::MatrixXd m(rows, cols);
  auto it = row_major.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  return m;
}

}  // namespace handsim_test
