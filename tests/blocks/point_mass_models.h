// Task-space models with closed-form terms, for the controller tests: their M, V qd, G, r and J
// are simple enough that a test can compute the controllers' torques by hand.
#pragma once

#include "blocks/compliance/task_space_model.h"

namespace handsim_test {

// A point mass m on a line, pulled by gravity g along -q, with the task coordinate
// r = r0 + a q: J = a, Jdot = 0, M = m, V = 0, G = m g.
class PointMassModel final : public handsim::TaskSpaceModel {
 public:
  PointMassModel(double m, double g, double r0, double a) : m_(m), g_(g), r0_(r0), a_(a) {}
  int num_dofs() const override { return 1; }
  void Compute(const handsim::DofVector& q, const handsim::DofVector&,
               handsim::TaskSpaceTerms* t) const override {
    t->mass = handsim::DofMatrix::Constant(1, 1, m_);
    t->coriolis = handsim::DofVector::Zero(1);
    t->gravity = handsim::DofVector::Constant(1, m_ * g_);
    t->r = r0_ + a_ * q[0];
    t->jacobian = handsim::DofVector::Constant(1, a_);
    t->jacobian_dot_qd = 0;
  }

 private:
  double m_, g_, r0_, a_;
};

}  // namespace handsim_test
