#include "blocks/assembly/assembly_strategy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "blocks/sources/signal_generator.h"
#include "framework/check.h"

namespace handsim::assembly {

namespace {

constexpr int kMaxSquares = 10000;

int SquareCount(double spacing, double e_max) {
  return std::clamp(static_cast<int>(std::ceil(e_max / spacing - 1e-12)), 1, kMaxSquares);
}

// The discrete state, one group.
enum Slot {
  kStatus,
  kStep,
  kArc,  // arc length along the search path [m]
  kCmdX,
  kCmdY,
  kRot,
  kPhase,  // centring sub-phase (CentringPhase)
  kDirX,
  kDirY,
  kTravel,  // along the current line search [m]; negative before the start point (reversal)
  kStartForce,
  kMinForce,
  kMinX,
  kMinY,
  kDropped,
  kSettleCount,
  kPrevX,
  kPrevY,
  kRepeats,
  kRotStart,
  kForceCmd,
  kSearchStep,  // the step (1 or 2) of the edge on which the hole was detected
  kSlots
};

enum CentringPhase {
  kNone = 0,
  kLineAlong = 1,
  kReturnAlong = 2,
  kPerpPlus = 3,
  kPerpMinus = 4,
  kReturnPerp = 5,
  kSettle = 6,
};

// Moves `from` towards `to` by at most `max_step`; returns true when it arrived.
bool MoveTowards(double* x, double* y, double to_x, double to_y, double max_step) {
  const double dx = to_x - *x, dy = to_y - *y;
  const double d = std::hypot(dx, dy);
  if (d <= max_step) {
    *x = to_x;
    *y = to_y;
    return true;
  }
  *x += dx / d * max_step;
  *y += dy / d * max_step;
  return false;
}

}  // namespace

SearchPathSample SearchPathPoint(double s, double spacing, double e_max) {
  SearchPathSample out;
  const int n = SquareCount(spacing, e_max);
  double start = 0;  // arc length at which square k's leading +x transition begins
  s = std::max(s, 0.0);
  for (int k = 1; k <= n; ++k) {
    const double h = k * spacing;
    const double length = spacing + 8 * h;
    if (s < start + length || k == n) {
      double u = s - start;
      // Segments: (direction, length, step) from (h - spacing, 0).
      const double lengths[6] = {spacing, h, 2 * h, 2 * h, 2 * h, h};
      const double dirs[6][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 0}, {0, 1}};
      Eigen::Vector2d p(h - spacing, 0);
      if (u > length) {
        out.finished = true;
        u = length;
      }
      for (int i = 0; i < 6; ++i) {
        const Eigen::Vector2d dir(dirs[i][0], dirs[i][1]);
        // A corner belongs to the edge that starts there.
        if (u < lengths[i] || i == 5) {
          out.point = p + dir * std::min(u, lengths[i]);
          out.direction = dir;
          out.step = dir.y() != 0 ? 1 : 2;
          return out;
        }
        p += dir * lengths[i];
        u -= lengths[i];
      }
    }
    start += length;
  }
  return out;  // not reached
}

double SearchPathLength(double spacing, double e_max) {
  const int n = SquareCount(spacing, e_max);
  return n * spacing + 8 * spacing * n * (n + 1) / 2.0;
}

AssemblyStrategy::AssemblyStrategy(const AssemblyStrategyOptions& o) : period_(o.period) {
  const auto CheckOption = [this](double value, double min, double max, bool min_open,
                                  const char* name) {
    const bool ok = std::isfinite(value) && (min_open ? value > min : value >= min) && value <= max;
    HANDSIM_THROW_UNLESS(ok, *this,
                         std::string("option ") + name + " = " + FormatNumber(value) +
                             " is outside its range " + (min_open ? "(" : "[") + FormatNumber(min) +
                             ", " +
                             (std::isinf(max) ? std::string("inf)") : FormatNumber(max) + "]"));
  };
  CheckOption(o.period, 0, kInfinity, true, "period");
  CheckOption(o.pressing_force, 0, kInfinity, true, "pressing_force");
  CheckOption(o.e_max, 0, kInfinity, true, "e_max");
  CheckOption(o.search_speed, 0, kInfinity, true, "search_speed");
  CheckOption(o.square_spacing, 0, kInfinity, true, "square_spacing");
  CheckOption(o.centring_speed, 0, kInfinity, true, "centring_speed");
  CheckOption(o.centring_range, 0, kInfinity, true, "centring_range");
  CheckOption(o.detection_ratio, 0, 1, true, "detection_ratio");
  CheckOption(o.hysteresis_ratio, 0, 1, true, "hysteresis_ratio");
  CheckOption(o.settle_tolerance, 0, kInfinity, true, "settle_tolerance");
  CheckOption(o.settle_time, 0, kInfinity, true, "settle_time");
  CheckOption(o.required_depth, 0, kInfinity, true, "required_depth");
  CheckOption(o.engaged_depth, 0, kInfinity, true, "engaged_depth");
  CheckOption(o.rotation_speed, 0, kInfinity, true, "rotation_speed");
  CheckOption(o.max_repeats, 0, 1e6, false, "max_repeats");
  CheckOption(o.timeout, 0, kInfinity, true, "timeout");

  DeclareVectorInputPort("force", 1);
  DeclareVectorInputPort("depth", 1);
  DeclareVectorInputPort("position", 2);

  pressing_force_ = DeclarePositiveParameter("pressing_force", o.pressing_force, "N",
                                             "F_c: normal force pressing the bolt on the surface");
  e_max_ = DeclarePositiveParameter("e_max", o.e_max, "m",
                                    "largest positioning error: radius of the searched disc");
  search_speed_ = DeclarePositiveParameter("search_speed", o.search_speed, "m/s",
                                           "speed along the concentric squares");
  square_spacing_ = DeclarePositiveParameter("square_spacing", o.square_spacing, "m",
                                             "spacing of the concentric squares");
  centring_speed_ = DeclarePositiveParameter("centring_speed", o.centring_speed, "m/s",
                                             "speed of the centring line searches");
  centring_range_ = DeclarePositiveParameter("centring_range", o.centring_range, "m",
                                             "longest travel of one centring line search");
  detection_ratio_ = DeclareNumericParameter(
      MakeParameterSpec("detection_ratio", Matrix::Constant(1, 1, o.detection_ratio), "1", 0, 1,
                        "force / F_c below which the hole's edge is detected", true));
  hysteresis_ratio_ = DeclareNumericParameter(
      MakeParameterSpec("hysteresis_ratio", Matrix::Constant(1, 1, o.hysteresis_ratio), "1", 0, 1,
                        "force rise over the minimum (/ F_c) that ends a line search", true));
  settle_tolerance_ = DeclarePositiveParameter("settle_tolerance", o.settle_tolerance, "m",
                                               "command-bolt distance counted as settled");
  settle_time_ =
      DeclarePositiveParameter("settle_time", o.settle_time, "s", "time settled before step 3");
  required_depth_ = DeclarePositiveParameter("required_depth", o.required_depth, "m",
                                             "penetration depth at which the task is done");
  engaged_depth_ = DeclarePositiveParameter("engaged_depth", o.engaged_depth, "m",
                                            "depth at which the rotation of step 3 stops");
  rotation_speed_ = DeclarePositiveParameter("rotation_speed", o.rotation_speed, "rad/s",
                                             "rotation about the bolt axis in step 3");
  max_repeats_ = DeclareNumericParameter("max_repeats", o.max_repeats, "1", 0, 1e6,
                                         "centring repeats before the search resumes");
  timeout_ = DeclarePositiveParameter("timeout", o.timeout, "s", "failed if not done by then");
  force_noise_std_ =
      DeclareNumericParameter("force_noise_std", o.force_noise_std, "N", 0, kInfinity,
                              "standard deviation of the noise on each sampled force reading");
  position_noise_std_ = DeclareNumericParameter(
      "position_noise_std", o.position_noise_std, "m", 0, kInfinity,
      "standard deviation of the noise on each sampled position reading, per axis");
  noise_seed_ = DeclareNumericParameter(
      "noise_seed", static_cast<double>(o.noise_seed), "1", 0, 9007199254740992.0,
      "selects the sensor noise sequence; the fraction is ignored");

  Vector initial = Vector::Zero(kSlots);
  initial[kStatus] = static_cast<double>(StrategyStatus::kSearching);
  initial[kStep] = SearchPathPoint(0, o.square_spacing, o.e_max).step;
  initial[kForceCmd] = o.pressing_force;
  initial[kMinForce] = kInfinity;
  DeclareDiscreteState(initial);
  DeclarePeriodicDiscreteUpdateEvent(period_, 0.0, &AssemblyStrategy::Update);

  DeclareVectorOutputPort("step", 1, &AssemblyStrategy::CalcStep, DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("position_command", 2, &AssemblyStrategy::CalcPosition,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("rotation_command", 1, &AssemblyStrategy::CalcRotation,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("force_command", 1, &AssemblyStrategy::CalcForce,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("status", 1, &AssemblyStrategy::CalcStatus,
                          DependsOn::NoInputs().Sampled());
}

namespace {

// What one sample of the strategy reads: its inputs, and its parameters (with the per-sample
// steps they give at the period).
struct StrategySample {
  double t, force, depth, pos_x, pos_y;
  double fc, spacing, e_max, detection_force, search_step, hyst, centring_step, range;
  double settle_tolerance, settle_time, required_depth, engaged_depth, rotation_step;
  double max_repeats, timeout, period;
};

// One update of the discrete state: x is the state at the sample, n the next state (starting as
// a copy of x). Each phase of the strategy is one function.
class StrategyUpdate {
 public:
  StrategyUpdate(const StrategySample& in, ConstVectorView x, VectorView* n)
      : in_(in), x_(x), n_(*n) {}

  void Run() {
    const auto status = static_cast<StrategyStatus>(static_cast<int>(x_[kStatus]));
    if (status == StrategyStatus::kDone || status == StrategyStatus::kFailed) return;
    n_[kForceCmd] = in_.fc;
    n_[kPrevX] = in_.pos_x;
    n_[kPrevY] = in_.pos_y;
    if (in_.t >= in_.timeout) {
      Finish(StrategyStatus::kFailed);
      return;
    }
    if (status != StrategyStatus::kPenetrating && in_.depth >= in_.engaged_depth) {
      // Already going in (the compliant bolt found the hole by itself): on to step 3.
      StartPenetrating();
      return;
    }
    switch (status) {
      case StrategyStatus::kSearching:
        Search();
        return;
      case StrategyStatus::kCentring:
        Centre();
        return;
      case StrategyStatus::kPenetrating:
        Penetrate();
        return;
      default:
        return;
    }
  }

 private:
  // Steps 1-2: along the concentric squares until the force drops over the hole's edge.
  void Search() {
    if (in_.force < in_.detection_force) {
      const SearchPathSample here = SearchPathPoint(x_[kArc], in_.spacing, in_.e_max);
      n_[kStatus] = static_cast<double>(StrategyStatus::kCentring);
      n_[kSearchStep] = here.step;
      BeginLine(here.direction.x(), here.direction.y(), kLineAlong);
      return;
    }
    n_[kArc] = x_[kArc] + in_.search_step;
    const SearchPathSample next = SearchPathPoint(n_[kArc], in_.spacing, in_.e_max);
    if (next.finished) {
      Finish(StrategyStatus::kFailed);
      return;
    }
    n_[kCmdX] = next.point.x();
    n_[kCmdY] = next.point.y();
    n_[kStep] = next.step;
  }

  // Centring: a line search for the force minimum along the edge, back to it, one across
  // (reversed if the force only rises), back to that minimum, then settling.
  void Centre() {
    double cx = n_[kCmdX], cy = n_[kCmdY];
    switch (static_cast<int>(x_[kPhase])) {
      case kLineAlong:
        AdvanceLine();
        if (in_.force > n_[kMinForce] + in_.hyst || n_[kTravel] > in_.range)
          n_[kPhase] = kReturnAlong;
        return;
      case kReturnAlong:
        if (MoveTowards(&cx, &cy, x_[kMinX], x_[kMinY], in_.centring_step)) {
          // The perpendicular search starts in +90 degrees from the edge's direction.
          BeginLine(-x_[kDirY], x_[kDirX], kPerpPlus);
          n_[kStep] = n_[kSearchStep] == 1 ? 2.0 : 1.0;
        }
        SetCommand(cx, cy);
        return;
      case kPerpPlus:
        AdvanceLine();
        if (in_.force > n_[kMinForce] + in_.hyst) {
          if (n_[kDropped] != 0) {
            n_[kPhase] = kReturnPerp;
          } else {  // the force only rose: the hole lies the other way
            n_[kPhase] = kPerpMinus;
            n_[kDirX] = -x_[kDirX];
            n_[kDirY] = -x_[kDirY];
            n_[kTravel] = -n_[kTravel];
          }
        } else if (n_[kTravel] > in_.range) {
          n_[kPhase] = kReturnPerp;
        }
        return;
      case kPerpMinus:
        AdvanceLine();
        if ((n_[kTravel] > 0 && in_.force > n_[kMinForce] + in_.hyst) || n_[kTravel] > in_.range)
          n_[kPhase] = kReturnPerp;
        return;
      case kReturnPerp:
        if (MoveTowards(&cx, &cy, x_[kMinX], x_[kMinY], in_.centring_step)) {
          n_[kPhase] = kSettle;
          n_[kSettleCount] = 0;
        }
        SetCommand(cx, cy);
        return;
      case kSettle:
      default:
        Settle();
        return;
    }
  }

  // The command follows the bolt (the hole's edge pulls it in) until the bolt stays within the
  // tolerance of the command, and slow, for settle_time.
  void Settle() {
    double cx = n_[kCmdX], cy = n_[kCmdY];
    MoveTowards(&cx, &cy, in_.pos_x, in_.pos_y, in_.centring_step);
    SetCommand(cx, cy);
    const double tol = in_.settle_tolerance;
    const double moved = std::hypot(in_.pos_x - x_[kPrevX], in_.pos_y - x_[kPrevY]);
    const double lag = std::hypot(in_.pos_x - x_[kCmdX], in_.pos_y - x_[kCmdY]);
    const double settle_speed = tol / in_.settle_time;
    n_[kSettleCount] = (lag < tol && moved < settle_speed * in_.period) ? x_[kSettleCount] + 1 : 0;
    if (n_[kSettleCount] * in_.period >= in_.settle_time) StartPenetrating();
  }

  // Step 3: all soft, compliance centre at the tip, the command following the bolt; press and
  // rotate until the keys engage, then hold the rotation until the depth is reached.
  void Penetrate() {
    double cx = n_[kCmdX], cy = n_[kCmdY];
    MoveTowards(&cx, &cy, in_.pos_x, in_.pos_y, in_.centring_step);
    SetCommand(cx, cy);
    if (in_.depth >= in_.required_depth) {
      Finish(StrategyStatus::kDone);
      n_[kStep] = 4;
      return;
    }
    if (in_.depth >= in_.engaged_depth) return;  // the keys are in: hold the rotation
    n_[kRot] = x_[kRot] + in_.rotation_step;
    if (n_[kRot] - x_[kRotStart] < 2 * std::numbers::pi) return;
    // A full turn and still shallow: centre again, or resume the search after max_repeats.
    n_[kRepeats] = x_[kRepeats] + 1;
    if (n_[kRepeats] > in_.max_repeats) {
      n_[kRepeats] = 0;
      n_[kStatus] = static_cast<double>(StrategyStatus::kSearching);
      n_[kStep] = SearchPathPoint(x_[kArc], in_.spacing, in_.e_max).step;
      // Leave the hole's region along the path before detecting again.
      n_[kArc] = x_[kArc] + 2 * in_.range;
    } else {
      n_[kStatus] = static_cast<double>(StrategyStatus::kCentring);
      n_[kStep] = n_[kSearchStep];
      BeginLine(1, 0, kLineAlong);
    }
  }

  void StartPenetrating() {
    n_[kStatus] = static_cast<double>(StrategyStatus::kPenetrating);
    n_[kStep] = 3;
    n_[kRotStart] = x_[kRot];
    n_[kPhase] = kNone;
  }

  // Done or failed: the force command drops to 0 and nothing changes any more.
  void Finish(StrategyStatus status) {
    n_[kStatus] = static_cast<double>(status);
    n_[kForceCmd] = 0;
  }

  void BeginLine(double dir_x, double dir_y, int phase) {
    n_[kPhase] = phase;
    n_[kDirX] = dir_x;
    n_[kDirY] = dir_y;
    n_[kTravel] = 0;
    n_[kStartForce] = in_.force;
    n_[kMinForce] = in_.force;
    n_[kMinX] = in_.pos_x;
    n_[kMinY] = in_.pos_y;
    n_[kDropped] = 0;
  }

  // One step of a line search: move on, and keep the position of the least force.
  void AdvanceLine() {
    n_[kCmdX] += n_[kDirX] * in_.centring_step;
    n_[kCmdY] += n_[kDirY] * in_.centring_step;
    n_[kTravel] += in_.centring_step;
    if (in_.force < n_[kMinForce]) {
      n_[kMinForce] = in_.force;
      n_[kMinX] = in_.pos_x;
      n_[kMinY] = in_.pos_y;
    }
    if (in_.force < n_[kStartForce] - in_.hyst) n_[kDropped] = 1;
  }

  void SetCommand(double cx, double cy) {
    n_[kCmdX] = cx;
    n_[kCmdY] = cy;
  }

  const StrategySample& in_;
  ConstVectorView x_;
  VectorView& n_;
};

}  // namespace

void AssemblyStrategy::Update(const Context& context, DiscreteValues* next_values) const {
  const ConstVectorView pos = EvalVectorInput(context, InputPortIndex{2});
  StrategySample in;
  in.t = context.get_time();
  in.force = EvalVectorInput(context, InputPortIndex{0})[0];
  in.depth = EvalVectorInput(context, InputPortIndex{1})[0];
  in.pos_x = pos[0];
  in.pos_y = pos[1];
  // Sensor noise, one independent draw per sample k and channel (a pure function of the seed
  // and k, so runs are reproducible on any thread).
  const double force_noise = P(context, force_noise_std_);
  const double position_noise = P(context, position_noise_std_);
  if (force_noise > 0 || position_noise > 0) {
    const auto seed = static_cast<std::uint64_t>(P(context, noise_seed_));
    const std::int64_t k = std::llround(in.t / period_);
    in.force += force_noise * SignalGenerator::StandardNormalSample(seed, 3 * k);
    in.pos_x += position_noise * SignalGenerator::StandardNormalSample(seed, 3 * k + 1);
    in.pos_y += position_noise * SignalGenerator::StandardNormalSample(seed, 3 * k + 2);
  }
  in.fc = P(context, pressing_force_);
  in.spacing = P(context, square_spacing_);
  in.e_max = P(context, e_max_);
  in.detection_force = P(context, detection_ratio_) * in.fc;
  in.search_step = P(context, search_speed_) * period_;
  in.hyst = P(context, hysteresis_ratio_) * in.fc;
  in.centring_step = P(context, centring_speed_) * period_;
  in.range = P(context, centring_range_);
  in.settle_tolerance = P(context, settle_tolerance_);
  in.settle_time = P(context, settle_time_);
  in.required_depth = P(context, required_depth_);
  in.engaged_depth = P(context, engaged_depth_);
  in.rotation_step = P(context, rotation_speed_) * period_;
  in.max_repeats = P(context, max_repeats_);
  in.timeout = P(context, timeout_);
  in.period = period_;
  VectorView n = next_values->get_mutable_vector();
  n = context.get_discrete_state();
  StrategyUpdate(in, context.get_discrete_state(), &n).Run();
}

void AssemblyStrategy::CalcStep(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kStep];
}

void AssemblyStrategy::CalcPosition(const Context& context, VectorView y) const {
  const ConstVectorView x = context.get_discrete_state();
  y[0] = x[kCmdX];
  y[1] = x[kCmdY];
}

void AssemblyStrategy::CalcRotation(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kRot];
}

void AssemblyStrategy::CalcForce(const Context& context, VectorView y) const {
  // Never above the present F_c, whatever the state holds.
  y[0] = std::clamp(context.get_discrete_state()[kForceCmd], 0.0, P(context, pressing_force_));
}

void AssemblyStrategy::CalcStatus(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kStatus];
}

}  // namespace handsim::assembly
