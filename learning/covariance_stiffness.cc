#include "learning/covariance_stiffness.h"

#include <Eigen/Eigenvalues>
#include <limits>
#include <sstream>

#include "learning/validation.h"

namespace handsim::learning {

namespace {
constexpr const char* kLearner = "StiffnessFromPerturbations";
}

Eigen::MatrixXd CovarianceAbout(const Eigen::Ref<const Eigen::MatrixXd>& displacements,
                                const Eigen::Ref<const Eigen::VectorXd>& reference) {
  if (reference.size() != displacements.cols()) {
    ThrowInvalidInput(kLearner, "reference x_r",
                      "has " + std::to_string(reference.size()) + " elements; the displacements have " +
                          std::to_string(displacements.cols()) + " columns");
  }
  RequireSampleCount(displacements, displacements.cols(), kLearner, "displacements",
                     "at least as many as dimensions, for an invertible covariance");
  RequireFinite(displacements, kLearner, "displacements");
  RequireFinite(reference, kLearner, "reference x_r");
  const Eigen::MatrixXd about = displacements.rowwise() - reference.transpose();
  return about.transpose() * about / static_cast<double>(displacements.rows());  // eq 9's braces
}

Eigen::MatrixXd StiffnessFromPerturbations(const Eigen::Ref<const Eigen::MatrixXd>& displacements,
                                           const Eigen::Ref<const Eigen::VectorXd>& reference,
                                           double alpha, StiffnessForm form) {
  RequireInRange(alpha, std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                 kLearner, "alpha", "J");
  const Eigen::MatrixXd covariance = CovarianceAbout(displacements, reference);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  const double largest = eigen.eigenvalues().maxCoeff();
  const double smallest = eigen.eigenvalues().minCoeff();
  if (!(smallest > 1e-12 * largest) || !(largest > 0.0)) {
    const Eigen::Index axis = [&] {
      Eigen::Index index;
      eigen.eigenvalues().minCoeff(&index);
      return index;
    }();
    std::ostringstream problem;
    problem << "covariance about x_r is singular (eigenvalues " << smallest << " to " << largest
            << "; no perturbation along direction " << eigen.eigenvectors().col(axis).transpose()
            << "): perturb the object in every direction or drop that coordinate";
    ThrowInvalidInput(kLearner, "displacements", problem.str());
  }
  if (form == StiffnessForm::kDiagonal) {
    // paper 002 eq 9 in the object frame, as the paper uses it (section V.B): the inverse of the
    // covariance's diagonal, each axis's variance about x_r.
    return Eigen::MatrixXd((alpha / covariance.diagonal().array()).matrix().asDiagonal());
  }
  // paper 002 eq 9: alpha Sigma^-1 (from the eigen-decomposition: symmetric by construction).
  return alpha * eigen.eigenvectors() * eigen.eigenvalues().cwiseInverse().asDiagonal() *
         eigen.eigenvectors().transpose();
}

}  // namespace handsim::learning
