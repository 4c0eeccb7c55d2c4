// AssemblyStrategy: the supervisor of paper 000's grooved-bolt assembly (section 2) as a
// discrete-state block: press the bolt on the surface with F_c, search along concentric squares
// within e_max, centre on the hole's edge, then penetrate while rotating until the depth is
// reached.
//
// Frame: the surface plane (x, y) with the origin at the bolt's start; positions are commands to
// the compliant hand. The search path (SearchPathPoint) is the concentric squares of half-sides
// h_k = k * spacing, k = 1..ceil(e_max / spacing); square k starts on the +x axis at (h_k, 0),
// runs +y to (h_k, h_k), -x to (-h_k, h_k), -y to (-h_k, -h_k), +x to (h_k, -h_k), +y back to
// (h_k, 0), then +x by one spacing to the next square. Edges along y are step 1 (the hand stiff
// along Oy, soft along Ox), edges along x step 2.
//
// Hole detection and centring (the measured normal force drops over the hole's edge, eq 20): when
// the force falls below detection_ratio * F_c, the bolt is moved on along the current edge until
// the force passes its minimum (rises by hysteresis_ratio * F_c), brought back to the position of
// the minimum, then searched likewise along the perpendicular axis (first +, reversed if the force
// only rises), brought back to that minimum, and let settle with the command following the bolt
// (the compliant hand lets the hole's edge pull it in). Then step 3: keep pressing with F_c,
// rotate about the bolt axis at rotation_speed until the depth starts to grow (engaged_depth),
// hold the rotation, done when required_depth is reached. A depth past engaged_depth during the
// search or centring (the compliant bolt found the hole by itself) goes straight to step 3. If a
// full turn gives no penetration, the centring is repeated ("repeated if shallow"); after
// max_repeats the square search resumes.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "framework/leaf_system.h"

namespace handsim::assembly {

/// The codes of the "status" output.
enum class StrategyStatus {
  kSearching = 0,    ///< following the concentric squares
  kCentring = 1,     ///< hole edge detected: line searches for the force minimum, settling
  kPenetrating = 2,  ///< step 3: pressing and rotating until the depth is reached
  kDone = 3,         ///< required depth reached (step 4); force command 0
  kFailed = 4,       ///< timeout, or the search path ended without finding the hole; force 0
};

struct SearchPathSample {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       ///< [m]
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit, along the current edge
  int step = 2;           ///< 1 on an edge along y, 2 on an edge along x
  bool finished = false;  ///< s is beyond the path's end (the point is the end)
};

/// The point at arc length s >= 0 [m] along the concentric-square path described at the top, for
/// square spacing > 0 and e_max > 0 [m] (at most 10000 squares are used).
SearchPathSample SearchPathPoint(double s, double spacing, double e_max);

/// The path's total length [m]: sum over k of (spacing + 8 h_k).
double SearchPathLength(double spacing, double e_max);

struct AssemblyStrategyOptions {
  double period = 1e-3;            ///< [s], > 0: the supervisor's sampling period
  double pressing_force = 10.0;    ///< F_c [N], > 0
  double e_max = 0.025;            ///< [m], > 0: the largest positioning error searched
  double search_speed = 0.04;      ///< [m/s], > 0: along the squares
  double square_spacing = 0.004;   ///< [m], > 0: between concentric squares
  double centring_speed = 0.01;    ///< [m/s], > 0: during the line searches
  double centring_range = 0.008;   ///< [m], > 0: longest travel of one line search
  double detection_ratio = 0.95;   ///< [1], (0, 1): force / F_c below which a hole is detected
  double hysteresis_ratio = 0.02;  ///< [1], (0, 1): rise over the minimum that ends a search
  double settle_tolerance = 5e-5;  ///< [m], > 0: command-bolt distance counted as settled
  double settle_time = 0.02;       ///< [s], > 0: how long the bolt must stay settled
  double required_depth = 0.005;   ///< [m], > 0: depth at which the task is done
  double engaged_depth = 5e-4;     ///< [m], > 0: depth at which the rotation stops
  double rotation_speed = 2.0;     ///< [rad/s], > 0: about the bolt axis in step 3
  double max_repeats = 3;          ///< [1], >= 0: centring repeats before the search resumes
  double timeout = 60.0;           ///< [s], > 0: failed if not done by then
  /// Gaussian noise on the sensor readings the strategy samples (issue 19's failure cases), each
  /// sample independent: the force [N] and the bolt position (per axis) [m], >= 0; 0 is off.
  double force_noise_std = 0;
  double position_noise_std = 0;
  std::uint64_t noise_seed = 0;  ///< selects the noise sequence, in [0, 2^53]
};

/// Inputs: "force" (1) [N] measured normal contact force; "depth" (1) [m] penetration depth;
/// "position" (2) [m] measured bolt position. Outputs (all from the discrete state, no direct
/// feedthrough): "step" (1) [1]: 1, 2, 3, 4 = done; "position_command" (2) [m];
/// "rotation_command" (1) [rad]; "force_command" (1) [N], in [0, F_c]; "status" (1) [1]: a
/// StrategyStatus code. Parameters (names as the option fields, units as listed there, ranges as
/// stated): pressing_force, e_max, search_speed, square_spacing, centring_speed, centring_range,
/// detection_ratio, hysteresis_ratio, settle_tolerance, settle_time, required_depth,
/// engaged_depth, rotation_speed, max_repeats, timeout. The period is structural.
class AssemblyStrategy final : public LeafSystem {
 public:
  /// Throws DiagramError naming the option when one is outside its range.
  explicit AssemblyStrategy(const AssemblyStrategyOptions& options = {});
  double period() const { return period_; }

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcStep(const Context& context, VectorView y) const;
  void CalcPosition(const Context& context, VectorView y) const;
  void CalcRotation(const Context& context, VectorView y) const;
  void CalcForce(const Context& context, VectorView y) const;
  void CalcStatus(const Context& context, VectorView y) const;
  double P(const Context& context, ParameterIndex index) const {
    return context.get_numeric_parameter_scalar(index);
  }

  double period_;
  ParameterIndex pressing_force_, e_max_, search_speed_, square_spacing_, centring_speed_,
      centring_range_, detection_ratio_, hysteresis_ratio_, settle_tolerance_, settle_time_,
      required_depth_, engaged_depth_, rotation_speed_, max_repeats_, timeout_;
  ParameterIndex force_noise_std_, position_noise_std_, noise_seed_;
};

}  // namespace handsim::assembly
