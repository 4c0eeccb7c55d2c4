#include "blocks/compliance/gf_tuner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "framework/check.h"

namespace handsim {

GfTuner::GfTuner(const GfTunerSettings& s) : period_(s.period), n_(s.samples_above_F_L1) {
  HANDSIM_THROW_UNLESS(s.period > 0 && std::isfinite(s.period), *this,
                       "the sample period must be > 0 s and finite, not " + FormatNumber(s.period));
  HANDSIM_THROW_UNLESS(
      s.samples_above_F_L1 >= 1, *this,
      "samples_above_F_L1 (N) must be >= 1, not " + std::to_string(s.samples_above_F_L1));
  HANDSIM_THROW_UNLESS(
      s.initial_G_f > 0 && std::isfinite(s.initial_G_f), *this,
      "initial_G_f must be > 0 m/(N*s^2) and finite, not " + FormatNumber(s.initial_G_f));
  HANDSIM_THROW_UNLESS(s.F_L1 >= 0 && std::isfinite(s.F_L1), *this,
                       "F_L1 must be >= 0 N and finite, not " + FormatNumber(s.F_L1));
  HANDSIM_THROW_UNLESS(s.F_L2 >= s.F_L1 && std::isfinite(s.F_L2), *this,
                       "F_L2 must be >= F_L1 (" + FormatNumber(s.F_L1) + " N) and finite, not " +
                           FormatNumber(s.F_L2));
  HANDSIM_THROW_UNLESS(s.decay > 0 && s.decay <= 1, *this,
                       "decay must lie in (0, 1], not " + FormatNumber(s.decay));

  initial_g_f_ = DeclarePositiveParameter("initial_G_f", s.initial_G_f, "m/(N*s^2)",
                                          "G_f before tuning (large: very compliant)");
  f_l1_ = DeclareNumericParameter("F_L1", s.F_L1, "N", 0, kInfinity,
                                  "contact force above which tuning starts (after N samples)");
  f_l2_ = DeclareNumericParameter("F_L2", s.F_L2, "N", 0, kInfinity,
                                  "contact force above which G_f is frozen (>= F_L1)");
  ParameterSpec decay{"decay", Matrix::Constant(1, 1, s.decay),
                      "1",     0,
                      1,       "factor applied to G_f at each sample while tuning"};
  decay.min_exclusive = true;
  decay_ = DeclareNumericParameter(std::move(decay));
  HANDSIM_THROW_UNLESS(s.tuning_end >= 0, *this,
                       "tuning_end must be >= 0 s, not " + FormatNumber(s.tuning_end));
  if (std::isfinite(s.tuning_end))
    tuning_end_ = DeclareNumericParameter("tuning_end", s.tuning_end, "s", 0, kInfinity,
                                          "end of the tuning phase: G_f frozen from then on");
  DeclareVectorInputPort("f_s", 1);
  DeclareDiscreteState(Eigen::Vector3d(s.initial_G_f, 0, 0));
  DeclareVectorOutputPort("G_f", 1, &GfTuner::CalcGf, DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("frozen", 1, &GfTuner::CalcFrozen, DependsOn::NoInputs().Sampled());
  DeclareInitializationDiscreteUpdateEvent(&GfTuner::Initialize);
  DeclarePeriodicDiscreteUpdateEvent(s.period, 0.0, &GfTuner::Update);
}

void GfTuner::Initialize(const Context& context, DiscreteValues* next) const {
  VectorView x = next->get_mutable_vector();
  x[kGfState] = context.get_numeric_parameter_scalar(initial_g_f_);
  x[kCountState] = 0;
  x[kFrozenState] = 0;
}

void GfTuner::Update(const Context& context, DiscreteValues* next) const {
  const ConstVectorView x = context.get_discrete_state();
  VectorView n = next->get_mutable_vector();
  n = x;
  if (x[kFrozenState] != 0) return;
  if (tuning_end_.is_valid() &&
      context.get_time() >= context.get_numeric_parameter_scalar(tuning_end_)) {
    n[kFrozenState] = 1;
    return;
  }
  const double f = EvalVectorInput(context, InputPortIndex{0})[0];
  if (f > context.get_numeric_parameter_scalar(f_l2_)) {
    n[kFrozenState] = 1;
    return;
  }
  const bool above = f > context.get_numeric_parameter_scalar(f_l1_);
  n[kCountState] = above ? std::min(x[kCountState] + 1, static_cast<double>(n_)) : 0.0;
  if (n[kCountState] >= n_)
    n[kGfState] = context.get_numeric_parameter_scalar(decay_) * x[kGfState];
}

void GfTuner::CalcGf(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kGfState];
}

void GfTuner::CalcFrozen(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kFrozenState];
}

}  // namespace handsim
