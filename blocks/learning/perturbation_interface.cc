#include "blocks/learning/perturbation_interface.h"

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "framework/check.h"

namespace handsim {

namespace {

constexpr const char* kBlock = "PerturbationInterface";

void RequireOption(bool ok, const char* option, const std::string& allowed, double value) {
  HANDSIM_THROW_UNLESS(
      ok, kBlock,
      std::string("option '") + option + "' must be " + allowed + ", not " + FormatNumber(value));
}

// The options are checked here, before BandPassFilter sees them, so that errors name this block.
learning::BandPassFilter MakeFilter(const PerturbationInterfaceOptions& o) {
  const bool cartesian = o.space == StiffnessSpace::kCartesian;
  RequireOption(!cartesian || o.channels == 3, "channels", "3 in Cartesian space", o.channels);
  RequireOption(o.channels >= 1 && o.channels <= 64, "channels", "in [1, 64]", o.channels);
  RequireOption(o.sample_period > 0 && o.sample_period <= 1, "sample_period", "in (0, 1] s",
                o.sample_period);
  const double nyquist = 0.5 / o.sample_period;
  RequireOption(o.band_low > 0 && o.band_low < o.band_high, "band_low", "in (0, band_high) Hz",
                o.band_low);
  RequireOption(o.band_high < nyquist, "band_high",
                "below the Nyquist frequency " + FormatNumber(nyquist) + " Hz", o.band_high);
  RequireOption(o.sections_per_edge >= 1 && o.sections_per_edge <= 8, "sections_per_edge",
                "in [1, 8]", o.sections_per_edge);
  RequireOption(o.k_min <= o.k_max, "k_min", "<= k_max", o.k_min);
  RequireOption(o.lambda_low < o.lambda_high, "lambda_low", "< lambda_high", o.lambda_low);
  RequireOption(!o.pressure || (o.k_min <= o.k_d && o.k_d <= o.k_max), "k_d", "in [k_min, k_max]",
                o.k_d);
  RequireOption(!o.pressure || o.psi_low < o.psi_high, "psi_low", "< psi_high", o.psi_low);
  const double samples = std::round(o.window / o.sample_period);
  RequireOption(std::isfinite(o.window) && samples >= 2 && samples <= 1e5, "window",
                "2 to 10^5 sample periods long (s)", o.window);
  learning::BandPassOptions band;
  band.low_hz = o.band_low;
  band.high_hz = o.band_high;
  band.sample_period = o.sample_period;
  band.sections_per_edge = o.sections_per_edge;
  return learning::BandPassFilter(band, o.channels);
}

}  // namespace

PerturbationInterface::PerturbationInterface(const PerturbationInterfaceOptions& options)
    : options_(options),
      filter_(MakeFilter(options)),
      n_(options.channels),
      window_samples_(static_cast<int>(std::round(options.window / options.sample_period))),
      stiffness_size_(options.space == StiffnessSpace::kCartesian ? 9 : options.channels) {
  const bool cartesian = options.space == StiffnessSpace::kCartesian;
  const std::string k_unit = cartesian ? "N/m" : "N*m/rad";
  const std::string u2 = options.interaction_unit + "^2";
  interaction_ = DeclareVectorInputPort("interaction", n_).index();
  if (options.pressure) pressure_ = DeclareVectorInputPort("grasp_pressure", 1).index();
  k_min_ = DeclareNumericParameter("k_min", options.k_min, k_unit, 0.0, 1e6,
                                   "lowest stiffness (paper 004: 70 N/m), eq 8 and 12");
  k_max_ = DeclareNumericParameter("k_max", options.k_max, k_unit, 0.0, 1e6,
                                   "highest stiffness (paper 004: 1000 N/m), eq 8 and 12");
  lambda_low_ = DeclareNumericParameter("lambda_low", options.lambda_low, u2, 0.0, kInfinity,
                                        "interaction variance where the stiffness starts to fall");
  lambda_high_ = DeclareNumericParameter("lambda_high", options.lambda_high, u2, 0.0, kInfinity,
                                         "interaction variance of the largest decrease");
  if (options.pressure) {
    k_d_ = DeclareNumericParameter("k_d", options.k_d, k_unit, 0.0, 1e6,
                                   "default stiffness without interaction (paper 004: 535 N/m), "
                                   "eq 12");
    psi_low_ = DeclareNumericParameter("psi_low", options.psi_low, "Pa", 0.0, kInfinity,
                                       "grasp pressure where the stiffness starts to rise, eq 12");
    psi_high_ = DeclareNumericParameter("psi_high", options.psi_high, "Pa", 0.0, kInfinity,
                                        "grasp pressure that gives k_max, eq 12");
  }
  // One state group: filter delays, the window's ring of samples, how many samples it holds,
  // where the next goes, and the held outputs.
  filter_offset_ = 0;
  ring_offset_ = filter_offset_ + filter_.state_rows() * n_;
  count_offset_ = ring_offset_ + n_ * window_samples_;
  next_offset_ = count_offset_ + 1;
  stiffness_offset_ = next_offset_ + 1;
  covariance_offset_ = stiffness_offset_ + stiffness_size_;
  Vector initial = Vector::Zero(covariance_offset_ + n_ * n_);
  // Before the first sample: the default stiffness (k_max, or k_d with pressure) everywhere.
  const double k0 = options.pressure ? options.k_d : options.k_max;
  for (int i = 0; i < (cartesian ? 3 : n_); ++i)
    initial[stiffness_offset_ + (cartesian ? 4 * i : i)] = k0;
  DeclareDiscreteState(initial);
  DeclareVectorOutputPort("stiffness", stiffness_size_, &PerturbationInterface::CalcStiffness,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("covariance", n_ * n_, &PerturbationInterface::CalcCovariance,
                          DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(options.sample_period, 0.0, &PerturbationInterface::Update);
}

void PerturbationInterface::CheckParameters(const Context& context) const {
  const auto p = [&context](ParameterIndex i) { return context.get_numeric_parameter_scalar(i); };
  HANDSIM_THROW_UNLESS(p(k_min_) <= p(k_max_), *this,
                       "parameters 'k_min' (" + FormatNumber(p(k_min_)) + ") and 'k_max' (" +
                           FormatNumber(p(k_max_)) + "): need k_min <= k_max");
  HANDSIM_THROW_UNLESS(p(lambda_low_) < p(lambda_high_), *this,
                       "parameters 'lambda_low' (" + FormatNumber(p(lambda_low_)) +
                           ") and 'lambda_high' (" + FormatNumber(p(lambda_high_)) +
                           "): need lambda_low < lambda_high");
  if (!options_.pressure) return;
  HANDSIM_THROW_UNLESS(
      p(k_min_) <= p(k_d_) && p(k_d_) <= p(k_max_), *this,
      "parameter 'k_d' (" + FormatNumber(p(k_d_)) + ") must lie in [k_min, k_max]");
  HANDSIM_THROW_UNLESS(p(psi_low_) < p(psi_high_), *this,
                       "parameters 'psi_low' (" + FormatNumber(p(psi_low_)) + ") and 'psi_high' (" +
                           FormatNumber(p(psi_high_)) + "): need psi_low < psi_high");
}

learning::PerturbationStiffnessMap PerturbationInterface::PerturbationMap(
    const Context& context) const {
  const auto p = [&context](ParameterIndex i) { return context.get_numeric_parameter_scalar(i); };
  learning::PerturbationStiffnessMap map;
  map.k_min = p(k_min_);
  map.k_max = p(k_max_);
  map.lambda_low = p(lambda_low_);
  map.lambda_high = p(lambda_high_);
  return map;
}

learning::PressureStiffnessMap PerturbationInterface::PressureMap(const Context& context) const {
  const auto p = [&context](ParameterIndex i) { return context.get_numeric_parameter_scalar(i); };
  learning::PressureStiffnessMap map;
  map.k_min = p(k_min_);
  map.k_default = p(k_d_);
  map.k_max = p(k_max_);
  map.psi_low = p(psi_low_);
  map.psi_high = p(psi_high_);
  map.lambda_low = p(lambda_low_);
  map.lambda_high = p(lambda_high_);
  return map;
}

void PerturbationInterface::Update(const Context& context, DiscreteValues* next) const {
  CheckParameters(context);
  VectorView x = next->get_mutable_vector();
  const ConstVectorView u = EvalVectorInput(context, interaction_);
  const double psi = options_.pressure ? EvalVectorInput(context, pressure_)[0] : 0.0;
  // Band-pass the new sample (section 4.1) straight into its slot of the window's ring.
  Eigen::Map<Eigen::MatrixXd> filter_state(x.data() + filter_offset_, filter_.state_rows(), n_);
  Eigen::Map<Eigen::MatrixXd> ring(x.data() + ring_offset_, n_, window_samples_);
  const int slot = static_cast<int>(x[next_offset_]);
  filter_.Step(filter_state, u, ring.col(slot));
  x[next_offset_] = (slot + 1) % window_samples_;
  const int count = std::min(static_cast<int>(x[count_offset_]) + 1, window_samples_);
  x[count_offset_] = count;
  // eq 7 over the samples in the window (the first `count` slots until it is full).
  Eigen::Map<Eigen::MatrixXd> sigma(x.data() + covariance_offset_, n_, n_);
  learning::SampleCovariance(ring.leftCols(count), sigma);
  // Gamma_i of eq 8, or eq 12 with the grasp pressure, for one intensity (eigenvalue or
  // diagonal element) [u^2]; the maps are built once per sample.
  const learning::PerturbationStiffnessMap perturbation = PerturbationMap(context);
  const learning::PressureStiffnessMap pressure =
      options_.pressure ? PressureMap(context) : learning::PressureStiffnessMap{};
  const auto gamma = [&](double lambda) {
    return options_.pressure ? learning::PressureAndPerturbationStiffness(psi, lambda, pressure)
                             : learning::PerturbationStiffness(lambda, perturbation);
  };
  if (options_.space == StiffnessSpace::kCartesian) {
    Eigen::Map<Eigen::Matrix3d> stiffness(x.data() + stiffness_offset_);
    stiffness = learning::StiffnessAlongCovarianceAxes(Eigen::Matrix3d(sigma), gamma);  // eq 10
  } else {
    // Joint space: each joint from its own variance, Sigma's diagonal (section 4.1).
    for (int i = 0; i < n_; ++i) x[stiffness_offset_ + i] = gamma(sigma(i, i));
  }
}

void PerturbationInterface::CalcStiffness(const Context& context, VectorView stiffness) const {
  stiffness = context.get_discrete_state().segment(stiffness_offset_, stiffness_size_);
}

void PerturbationInterface::CalcCovariance(const Context& context, VectorView covariance) const {
  covariance = context.get_discrete_state().segment(covariance_offset_, n_ * n_);
}

}  // namespace handsim
