#include "diagrams/paper002/bulb_demonstration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "blocks/sinks/signal_log.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/check.h"
#include "framework/diagram_builder.h"
#include "plants/robots/bulb_in_socket.h"

namespace handsim {

TwistingDemonstrator::TwistingDemonstrator(const TwistingDemonstratorOptions& o) : axis_(o.axis) {
  HANDSIM_THROW_UNLESS(std::abs(o.axis.norm() - 1) <= 1e-9, *this,
                       "axis must be a unit vector; its norm is " + FormatNumber(o.axis.norm()));
  stiffness_ = DeclareNumericParameter("stiffness", o.stiffness, "N*m/rad", 0, kInfinity,
                                       "the grip's torsional stiffness about the axis");
  damping_ = DeclareNumericParameter("damping", o.damping, "N*m*s/rad", 0, kInfinity,
                                     "the grip's torsional damping about the axis");
  pace_ = DeclarePositiveParameter("pace", o.pace, "rad/s", "rate of the reference angle");
  goal_ = DeclarePositiveParameter("goal", o.goal, "rad", "where the reference angle stops");
  DeclareVectorInputPort("angle", 1);
  DeclareVectorInputPort("velocity", 6);
  // The thumb and the index finger pinch the bulb on opposite sides, each giving half the
  // torque (their tangential forces are opposite: the net force on the bulb is zero).
  for (const char* finger : {"thumb_wrench", "index_wrench"})
    DeclareVectorOutputPort(finger, 6, [this](const Context& c, VectorView w) {
      w.head<3>().setZero();
      w.tail<3>() = 0.5 * Torque(c) * axis_;
    });
  DeclareVectorOutputPort("torque", 1,
                          [this](const Context& c, VectorView tau) { tau[0] = Torque(c); });
  DeclareVectorOutputPort("reference", 1, &TwistingDemonstrator::CalcReference,
                          DependsOn::NoInputs());
}

void TwistingDemonstrator::CalcReference(const Context& context, VectorView reference) const {
  reference[0] = std::min(context.get_numeric_parameter_scalar(pace_) * context.get_time(),
                          context.get_numeric_parameter_scalar(goal_));
}

double TwistingDemonstrator::Torque(const Context& context) const {
  const double pace = context.get_numeric_parameter_scalar(pace_);
  const double goal = context.get_numeric_parameter_scalar(goal_);
  const double ramp = pace * context.get_time();
  const double theta_r = std::min(ramp, goal), rate_r = ramp < goal ? pace : 0.0;
  const double theta = EvalVectorInput(context, InputPortIndex(0))[0];
  const double omega = EvalVectorInput(context, InputPortIndex(1)).tail<3>().dot(axis_);
  return context.get_numeric_parameter_scalar(stiffness_) * (theta_r - theta) +
         context.get_numeric_parameter_scalar(damping_) * (rate_r - omega);
}

namespace {

constexpr double kDegree = std::numbers::pi / 180;
constexpr double kLogPeriod = 0.01;  // 100 Hz, SynTouch BioTac's rate
constexpr double kHold = 1.0;        // [s] the person holds the goal before letting go
constexpr int kTrials = 10;          // the paper's repetitions
constexpr int kFigureTrial = 5;      // Fig 11 and 12a show trial 5

double TrialDuration() {
  const TwistingDemonstratorOptions o;
  return o.goal / o.pace + kHold;
}

}  // namespace

std::unique_ptr<Diagram> BuildBulbDemonstration(const BulbTrial& trial) {
  DiagramBuilder b;
  BulbInSocketOptions bulb_options;
  bulb_options.run_torque = trial.run_torque;
  bulb_options.seat_torque = trial.seat_torque;
  auto* bulb = b.AddNamedSystem<BulbInSocket>("bulb", bulb_options);
  TwistingDemonstratorOptions person;
  person.axis = bulb_options.axis;
  auto* fingers = b.AddNamedSystem<TwistingDemonstrator>("demonstrator", person);
  b.Connect(*bulb, "angle", *fingers, "angle");
  b.Connect(*bulb, "velocity", *fingers, "velocity");
  b.Connect(*fingers, "thumb_wrench", *bulb, "contact_wrench");
  b.Connect(*fingers, "index_wrench", *bulb, "external_wrench");
  b.ExportOutput(bulb->get_output_port("angle"), "angle");
  b.ExportOutput(fingers->get_output_port("reference"), "reference");
  b.ExportOutput(fingers->get_output_port("torque"), "torque");
  b.ExportOutput(bulb->get_output_port("resistance"), "resistance");
  b.ExportOutput(bulb->get_output_port("completion"), "completion");
  b.ExportOutput(bulb->get_output_port("pose"), "pose");
  return b.Build("bulb_demonstration_trial");
}

learning::WindowedImpedanceOptions BulbEstimationOptions() {
  learning::WindowedImpedanceOptions o;
  o.window_samples = 20;
  o.hop_samples = 20;
  o.stiffness_limit = 100e-3 / kDegree;       // 100 N*mm/deg = 5.73 N*m/rad
  o.reference_distance_limit = 60 * kDegree;  // 60 deg
  o.require_positive_semidefinite = true;
  // Only a window in which the bulb does not turn is degenerate; such windows are left out.
  o.fallback_stiffness = Eigen::MatrixXd::Constant(1, 1, o.stiffness_limit);
  return o;
}

std::vector<BulbWindow> EstimateBulbImpedance(const SignalLog& log, double max_angle,
                                              const learning::WindowedImpedanceOptions& options) {
  const int angle = log.ColumnIndex("angle"), torque = log.ColumnIndex("torque");
  const int rows = log.rows();
  Eigen::MatrixXd x(rows, 1), f(rows, 1);
  for (int r = 0; r < rows; ++r) {
    x(r, 0) = log.value(r, angle);
    f(r, 0) = log.value(r, torque);
  }
  std::vector<BulbWindow> windows;
  if (rows < options.window_samples) return windows;
  for (const learning::ImpedanceWindow& w : learning::EstimateWindowedImpedance(x, f, options)) {
    const auto xs = x.col(0).segment(w.first_sample, w.samples);
    if (w.degenerate || !(xs.maxCoeff() < max_angle)) continue;
    BulbWindow b;
    b.angle = xs.mean();
    b.completion = b.angle / max_angle;
    b.stiffness = w.stiffness(0, 0);
    b.reference = w.reference[0];
    b.mean_torque = f.col(0).segment(w.first_sample, w.samples).mean();
    b.constrained = w.constrained;
    windows.push_back(b);
  }
  return windows;
}

namespace {

DiagramEntry TrialEntry(const BulbTrial& trial, const std::string& name) {
  DiagramEntry e;
  e.name = name;
  e.paper = "002";
  e.description =
      "Section V.C's demonstration, simulated: a person's two-finger grip (a torsional spring "
      "about a reference turning at a steady pace) screws the bulb in; angle and torque recorded "
      "at 100 Hz for eq 13-14";
  e.duration = TrialDuration();
  e.simulator.integrator = "cvode-bdf";
  e.simulator.rtol = 1e-8;
  e.simulator.atol = 1e-10;
  e.log_period = kLogPeriod;
  e.build = [trial] { return BuildBulbDemonstration(trial); };
  e.units = {{"angle", "rad"},      {"reference", "rad"}, {"torque", "N*m"},
             {"resistance", "N*m"}, {"completion", "1"},  {"pose", "m"}};
  e.figures = {{"angle",
                "Fig 11's data: the bulb's angle and the demonstrator's reference",
                {"angle", "reference"},
                "rad"},
               {"torque",
                "The recorded torque and the socket's resistance",
                {"torque", "resistance"},
                "N*m"}};
  return e;
}

// The trials' resistances: a bulb and socket vary by thread wear, dust and the contact spring's
// preload; chosen as uniform +-40 % about the chosen 5 and 60 mN*m, seeded.
std::vector<BulbTrial> VariedTrials() {
  std::mt19937_64 random(2002);
  std::uniform_real_distribution<double> run(3e-3, 7e-3), seat(0.036, 0.084);
  std::vector<BulbTrial> trials(kTrials);
  for (BulbTrial& t : trials) {
    t.run_torque = run(random);
    t.seat_torque = seat(random);
  }
  return trials;
}

struct TrialSummary {
  double before = 0, after = 0;  // mean K before and after phi = 0.8 [N*m/rad]
  // (max - min) / mean of K before phi = 0.8, from the second window on: the first holds the
  // grip's start from rest (at t = 0 the damper gives d omega_r, 2.5 times the run torque).
  double first_phase_variation = 0;
  double first_window_ratio = 0;                  // the first window's K / the first phase's mean
  double mean_gap = 0, max_gap = 0, min_gap = 0;  // |x_r - angle| [rad], from the second window
  double true_gap_max = 0, true_gap_min = 0;      // |theta_r - theta| of the person [rad]
  double bound_ratio = 0;  // mean of K (60 deg) / mean torque: 1 when K = torque / dx_lim
  int windows = 0, constrained = 0;
};

TrialSummary Summarise(const SignalLog& log, const std::vector<BulbWindow>& windows,
                       double break_point) {
  TrialSummary s;
  double sum_before = 0, sum_after = 0, k_min = kInfinity, k_max = 0;
  int n_before = 0, n_after = 0;
  s.min_gap = kInfinity;
  for (const BulbWindow& w : windows) {
    // Fig 11's gap from the second window on, as the first phase's spread (see above).
    const double gap = std::abs(w.reference - w.angle);
    if (&w != &windows.front()) {
      s.mean_gap += gap / (windows.size() - 1);
      s.max_gap = std::max(s.max_gap, gap);
      s.min_gap = std::min(s.min_gap, gap);
    }
    s.bound_ratio += w.stiffness * 60 * kDegree / w.mean_torque / windows.size();
    s.constrained += w.constrained;
    if (w.completion <= break_point) {
      sum_before += w.stiffness;
      ++n_before;
      if (&w == &windows.front()) continue;
      k_min = std::min(k_min, w.stiffness);
      k_max = std::max(k_max, w.stiffness);
    } else {
      sum_after += w.stiffness;
      ++n_after;
    }
  }
  s.windows = static_cast<int>(windows.size());
  s.before = n_before ? sum_before / n_before : 0;
  s.after = n_after ? sum_after / n_after : 0;
  s.first_phase_variation = s.before > 0 ? (k_max - k_min) / s.before : 0;
  s.first_window_ratio =
      s.before > 0 && !windows.empty() ? windows.front().stiffness / s.before : 0;
  // The person's own lag over the recording up to the seat.
  const int angle = log.ColumnIndex("angle"), reference = log.ColumnIndex("reference"),
            completion = log.ColumnIndex("completion");
  s.true_gap_min = kInfinity;
  for (int r = 1; r < log.rows(); ++r) {
    if (!(log.value(r, completion) < 1)) break;
    const double gap = std::abs(log.value(r, reference) - log.value(r, angle));
    s.true_gap_max = std::max(s.true_gap_max, gap);
    s.true_gap_min = std::min(s.true_gap_min, gap);
  }
  return s;
}

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

StudyEntry DemonstrationStudy() {
  StudyEntry study;
  study.name = "bulb_demonstration";
  study.paper = "002";
  study.description =
      "Figs 11-12: eq 13-14 (dx_lim = 60 deg, k_lim = 100 N*mm/deg) over 10 simulated bulb "
      "demonstrations with varied resistance, the demonstrator's grip stiffness constant: whether "
      "K rises past phi = 0.8 and how x_r differs from the angle";
  study.run = [] {
    const learning::WindowedImpedanceOptions options = BulbEstimationOptions();
    const BulbInSocketOptions bulb;
    const TwistingDemonstratorOptions person;
    std::vector<KeyFigure> figures;
    bool all_rise = true, all_flat = true, all_vary = true, all_bound = true;
    double min_ratio = kInfinity, max_ratio = 0, worst_variation = 0, largest_gap = 0;
    double mean_gap = 0, k_over_person = 0, gap_range = 0, first_window = 0;
    double true_gap_min = kInfinity, true_gap_max = 0;
    const std::vector<BulbTrial> trials = VariedTrials();
    for (int i = 0; i < kTrials; ++i) {
      const PreparedDiagram prepared(TrialEntry(trials[i], "bulb_demonstration_trial"));
      const RunResult r = prepared.Run(prepared.DefaultRequest());
      if (!r.ok) throw SimulationError("bulb_demonstration: " + r.error);
      const std::vector<BulbWindow> windows = EstimateBulbImpedance(r.log, bulb.max_angle, options);
      const TrialSummary s = Summarise(r.log, windows, bulb.break_point);
      const double ratio = s.after / s.before;
      // "Increases significantly": at least twice the first phase's mean (chosen threshold).
      const bool rises = ratio >= 2;
      // "Quasi constant": the first phase's K within +-10 % of its mean (chosen threshold).
      const bool flat = s.first_phase_variation <= 0.2;
      // "The difference varies": its range is more than 10 % of its mean (chosen threshold).
      const bool varies = (s.max_gap - s.min_gap) > 0.1 * s.mean_gap;
      const bool bound = std::abs(s.bound_ratio - 1) < 0.25;
      all_rise &= rises;
      all_flat &= flat;
      all_vary &= varies;
      all_bound &= bound;
      min_ratio = std::min(min_ratio, ratio);
      max_ratio = std::max(max_ratio, ratio);
      worst_variation = std::max(worst_variation, s.first_phase_variation);
      largest_gap = std::max(largest_gap, s.max_gap);
      mean_gap += s.mean_gap / kTrials;
      gap_range = std::max(gap_range, (s.max_gap - s.min_gap) / s.mean_gap);
      first_window = std::max(first_window, s.first_window_ratio);
      true_gap_min = std::min(true_gap_min, s.true_gap_min);
      true_gap_max = std::max(true_gap_max, s.true_gap_max);
      k_over_person += s.before / person.stiffness / kTrials;
      const std::string trial = "trial " + std::to_string(i + 1);
      figures.push_back(
          {trial + ": K after phi = 0.8 / K before", ratio, "1", "",
           Format("K %.3g -> %.3g N*m/rad (mean of the windows before and after phi = 0.8)",
                  s.before, s.after) +
               Format("; the bulb's run and seat torques %.3g and %.3g mN*m",
                      trials[i].run_torque * 1e3, trials[i].seat_torque * 1e3) +
               "; " + std::to_string(s.windows) + " windows, " + std::to_string(s.constrained) +
               " with eq 14's bounds active"});
      figures.push_back(
          {trial + ": largest |x_r - angle|", s.max_gap / kDegree, "deg", "",
           Format("mean %.3g deg, smallest %.3g deg", s.mean_gap / kDegree, s.min_gap / kDegree) +
               Format("; the person's own lag theta_r - theta %.3g to %.3g deg",
                      s.true_gap_min / kDegree, s.true_gap_max / kDegree)});
      if (i + 1 == kFigureTrial) {
        // Figs 11 and 12a as numbers: every fourth window of the first phase, all of the last.
        for (std::size_t k = 0; k < windows.size(); ++k) {
          const BulbWindow& w = windows[k];
          if (w.completion <= bulb.break_point && k % 4 != 0) continue;
          figures.push_back(
              {Format("trial 5 (Figs 11, 12a) at phi = %.3f: K", w.completion), w.stiffness,
               "N*m/rad", "",
               Format("x_r %.4g deg, angle %.4g deg, mean torque %.3g mN*m", w.reference / kDegree,
                      w.angle / kDegree, w.mean_torque * 1e3)});
        }
      }
    }
    figures.push_back(
        {"Fig 12b: smallest K ratio (after / before phi = 0.8) over the 10 trials", min_ratio, "1",
         "",
         Format("largest %.3g; the demonstrator's grip stiffness is constant (1.8 N*m/rad) "
                "in every trial, so the rise comes from the data through eq 14's bounds",
                max_ratio),
         "Fig 12: the desired stiffness increases significantly during the last phase (after the "
         "break point phi = 0.8), in each of the 10 trials (here: K after >= 2 x K before)",
         Verdict(all_rise)});
    figures.push_back(
        {"Fig 12b: largest spread of K before phi = 0.8 (max - min) / mean", worst_variation, "1",
         "",
         Format("over the 10 trials, from the second window on; the first window (the grip's "
                "start from rest) gives up to %.3g x the first phase's mean",
                first_window),
         "Before the break point the stiffness is quasi constant (here: spread <= 20 % of the "
         "mean)",
         Verdict(all_flat)});
    figures.push_back(
        {"Fig 11: largest |x_r - angle| over the 10 trials", largest_gap / kDegree, "deg",
         "at most 60 (dx_lim)",
         Format("mean over the trials %.3g deg; its range within a trial at most %.3g of its mean",
                mean_gap / kDegree, gap_range) +
             Format("; the person's own theta_r - theta spans %.3g to %.3g deg: it varies, eq 14 "
                    "does not show it",
                    true_gap_min / kDegree, true_gap_max / kDegree),
         "Fig 11: the difference between the reference and the actual angle varies during the "
         "whole task (here: its range > 10 % of its mean in every trial)",
         Verdict(all_vary)});
    figures.push_back(
        {"K before phi = 0.8 / the demonstrator's grip stiffness", k_over_person, "1", "",
         "mean over the trials: what eq 13-14 return against the person's 1.8 N*m/rad"});
    figures.push_back(
        {"K x 60 deg / mean torque, within 25 % of 1 in every trial", all_bound ? 1.0 : 0.0, "1",
         "", "1: the estimate is the torque over dx_lim, the bound of eq 14, not the grip"});
    return figures;
  };
  return study;
}

}  // namespace

void RegisterBulbDemonstration(DiagramRegistry* registry) {
  registry->Add(TrialEntry(BulbTrial{}, "bulb_demonstration_trial"));
  registry->AddStudy(DemonstrationStudy());
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterBulbDemonstration);
