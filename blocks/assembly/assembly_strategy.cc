#include "blocks/assembly/assembly_strategy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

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

void CheckOption(double value, double min, double max, bool min_open, const char* name) {
  const bool ok = std::isfinite(value) && (min_open ? value > min : value >= min) && value <= max;
  if (!ok)
    throw DiagramError(std::string("AssemblyStrategy: option ") + name + " = " +
                       std::to_string(value) + " is outside its range " + (min_open ? "(" : "[") +
                       std::to_string(min) + ", " +
                       (std::isinf(max) ? std::string("inf)") : std::to_string(max) + "]"));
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

void AssemblyStrategy::Update(const Context& context, DiscreteValues* next_values) const {
  const ConstVectorView x = context.get_discrete_state();
  VectorView n = next_values->get_mutable_vector();
  n = x;
  const double t = context.get_time();
  const double fc = P(context, pressing_force_);
  const double spacing = P(context, square_spacing_), e_max = P(context, e_max_);
  const double force = EvalVectorInput(context, InputPortIndex{0})[0];
  const double depth = EvalVectorInput(context, InputPortIndex{1})[0];
  const ConstVectorView pos = EvalVectorInput(context, InputPortIndex{2});
  const double hyst = P(context, hysteresis_ratio_) * fc;
  const double centring_step = P(context, centring_speed_) * period_;
  const double range = P(context, centring_range_);

  const auto status = static_cast<StrategyStatus>(static_cast<int>(x[kStatus]));
  if (status == StrategyStatus::kDone || status == StrategyStatus::kFailed) return;
  n[kForceCmd] = fc;
  n[kPrevX] = pos[0];
  n[kPrevY] = pos[1];
  if (t >= P(context, timeout_)) {
    n[kStatus] = static_cast<double>(StrategyStatus::kFailed);
    n[kForceCmd] = 0;
    return;
  }
  const auto begin_line = [&](double dir_x, double dir_y, int phase) {
    n[kPhase] = phase;
    n[kDirX] = dir_x;
    n[kDirY] = dir_y;
    n[kTravel] = 0;
    n[kStartForce] = force;
    n[kMinForce] = force;
    n[kMinX] = pos[0];
    n[kMinY] = pos[1];
    n[kDropped] = 0;
  };
  const auto advance_line = [&]() {
    n[kCmdX] += n[kDirX] * centring_step;
    n[kCmdY] += n[kDirY] * centring_step;
    n[kTravel] += centring_step;
    if (force < n[kMinForce]) {
      n[kMinForce] = force;
      n[kMinX] = pos[0];
      n[kMinY] = pos[1];
    }
    if (force < n[kStartForce] - hyst) n[kDropped] = 1;
  };
  const auto perpendicular_step = [&]() { return n[kSearchStep] == 1 ? 2.0 : 1.0; };

  if (status != StrategyStatus::kPenetrating && depth >= P(context, engaged_depth_)) {
    // Already going in (the compliant bolt found the hole by itself): on to step 3.
    n[kStatus] = static_cast<double>(StrategyStatus::kPenetrating);
    n[kStep] = 3;
    n[kRotStart] = x[kRot];
    n[kPhase] = kNone;
    return;
  }
  switch (status) {
    case StrategyStatus::kSearching: {
      if (force < P(context, detection_ratio_) * fc) {
        const SearchPathSample here = SearchPathPoint(x[kArc], spacing, e_max);
        n[kStatus] = static_cast<double>(StrategyStatus::kCentring);
        n[kSearchStep] = here.step;
        begin_line(here.direction.x(), here.direction.y(), kLineAlong);
        return;
      }
      n[kArc] = x[kArc] + P(context, search_speed_) * period_;
      const SearchPathSample next = SearchPathPoint(n[kArc], spacing, e_max);
      if (next.finished) {
        n[kStatus] = static_cast<double>(StrategyStatus::kFailed);
        n[kForceCmd] = 0;
        return;
      }
      n[kCmdX] = next.point.x();
      n[kCmdY] = next.point.y();
      n[kStep] = next.step;
      return;
    }
    case StrategyStatus::kCentring: {
      const int phase = static_cast<int>(x[kPhase]);
      double cx = n[kCmdX], cy = n[kCmdY];
      switch (phase) {
        case kLineAlong:
          advance_line();
          if (force > n[kMinForce] + hyst || n[kTravel] > range) n[kPhase] = kReturnAlong;
          return;
        case kReturnAlong:
          if (MoveTowards(&cx, &cy, x[kMinX], x[kMinY], centring_step)) {
            // The perpendicular search starts in +90 degrees from the edge's direction.
            const double dx = -x[kDirY], dy = x[kDirX];
            begin_line(dx, dy, kPerpPlus);
            n[kStep] = perpendicular_step();
          }
          n[kCmdX] = cx;
          n[kCmdY] = cy;
          return;
        case kPerpPlus:
          advance_line();
          if (force > n[kMinForce] + hyst) {
            if (n[kDropped] != 0) {
              n[kPhase] = kReturnPerp;
            } else {  // the force only rose: the hole lies the other way
              n[kPhase] = kPerpMinus;
              n[kDirX] = -x[kDirX];
              n[kDirY] = -x[kDirY];
              n[kTravel] = -n[kTravel];
            }
          } else if (n[kTravel] > range) {
            n[kPhase] = kReturnPerp;
          }
          return;
        case kPerpMinus:
          advance_line();
          if ((n[kTravel] > 0 && force > n[kMinForce] + hyst) || n[kTravel] > range)
            n[kPhase] = kReturnPerp;
          return;
        case kReturnPerp:
          if (MoveTowards(&cx, &cy, x[kMinX], x[kMinY], centring_step)) {
            n[kPhase] = kSettle;
            n[kSettleCount] = 0;
          }
          n[kCmdX] = cx;
          n[kCmdY] = cy;
          return;
        case kSettle:
        default: {
          MoveTowards(&cx, &cy, pos[0], pos[1], centring_step);
          n[kCmdX] = cx;
          n[kCmdY] = cy;
          const double tol = P(context, settle_tolerance_);
          const double moved = std::hypot(pos[0] - x[kPrevX], pos[1] - x[kPrevY]);
          const double lag = std::hypot(pos[0] - x[kCmdX], pos[1] - x[kCmdY]);
          const double settle_speed = tol / P(context, settle_time_);
          n[kSettleCount] = (lag < tol && moved < settle_speed * period_) ? x[kSettleCount] + 1 : 0;
          if (n[kSettleCount] * period_ >= P(context, settle_time_)) {
            n[kStatus] = static_cast<double>(StrategyStatus::kPenetrating);
            n[kStep] = 3;
            n[kRotStart] = x[kRot];
            n[kPhase] = kNone;
          }
          return;
        }
      }
      return;
    }
    case StrategyStatus::kPenetrating: {
      // All soft, compliance centre at the tip: the command follows the bolt.
      double cx = n[kCmdX], cy = n[kCmdY];
      MoveTowards(&cx, &cy, pos[0], pos[1], centring_step);
      n[kCmdX] = cx;
      n[kCmdY] = cy;
      if (depth >= P(context, required_depth_)) {
        n[kStatus] = static_cast<double>(StrategyStatus::kDone);
        n[kStep] = 4;
        n[kForceCmd] = 0;
        return;
      }
      if (depth >= P(context, engaged_depth_)) return;  // the keys are in: hold the rotation
      n[kRot] = x[kRot] + P(context, rotation_speed_) * period_;
      if (n[kRot] - x[kRotStart] >= 2 * std::numbers::pi) {
        // A full turn and still shallow: centre again, or resume the search after max_repeats.
        n[kRepeats] = x[kRepeats] + 1;
        if (n[kRepeats] > P(context, max_repeats_)) {
          n[kRepeats] = 0;
          n[kStatus] = static_cast<double>(StrategyStatus::kSearching);
          const SearchPathSample resume = SearchPathPoint(x[kArc], spacing, e_max);
          n[kStep] = resume.step;
          // Leave the hole's region along the path before detecting again.
          n[kArc] = x[kArc] + 2 * range;
        } else {
          n[kStatus] = static_cast<double>(StrategyStatus::kCentring);
          n[kStep] = n[kSearchStep];
          begin_line(1, 0, kLineAlong);
        }
      }
      return;
    }
    default:
      return;
  }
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
