// TestDataGenerator: paper 000's "Strateg" module (section 3.3). Not a continuous block: it moves
// the bolt step by step along an imposed trajectory, evaluates the contact force at each step and
// writes the trajectory, the force and the torque variations dGama to a CSV file that DGamaSource
// (blocks/sources/dgama_source.h) plays back into the Fig 3 diagram.
//
// Frame: the hole's (origin at the hole centre, as EnvironmentContactForce). Trajectory:
//  1. coarse: the concentric-square path of AssemblyStrategy (SearchPathPoint, centred on the
//     start) in steps of coarse_step until the force drops below F_C: the hole's edge;
//  2. fine: along the current direction in steps of fine_step while the force falls, back to the
//     minimum when it rises; then perpendicular (first +90 degrees, reversed when the first step
//     raises the force), again to the minimum; the pair is repeated with the step halved until the
//     force is at most centre_force_ratio * F_C (the centre) or the step is below min_step. On
//     the surface the bolt's tip feels eq 20 alone (the groove only acts once it enters);
//  3. penetration: depth grows by depth_step; with the grooves not matching the force rises
//     (NormalContactForce), so the bolt is rotated by rotation_step (depth held) until the force
//     is at most zero_force_ratio * F_C, then pushed on to the required depth.
// At each step: wrench = ContactWrench(force, mu, step velocity) and dGama = map * wrench (eq 13-14
// folded into one 9 x 6 force-to-torque map given by the caller).
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "blocks/assembly/environment_contact_force.h"

namespace handsim::assembly {

struct TestDataOptions {
  HoleContactParameters contact;     ///< F_C = contact.pressing_force; hole centre at the origin
  double e_max = 0.025;              ///< [m] > 0: radius searched around the start
  double square_spacing = 0.004;     ///< [m] > 0: of the coarse square path (below 2 hole radii)
  double coarse_step = 5e-4;         ///< [m] > 0
  double fine_step = 5e-5;           ///< [m] > 0
  double min_step = 1e-9;            ///< [m] > 0: refinement stops below it
  double centre_force_ratio = 0.01;  ///< (0, 1): force / F_C counted as centred
  double zero_force_ratio = 0.02;    ///< (0, 1): force / F_C counted as zero (groove matched)
  double rotation_step = 1e-3;       ///< [rad] > 0
  double depth_step = 2e-4;          ///< [m] > 0
  double required_depth = 5e-3;      ///< [m] > 0
  double time_step = 1e-2;           ///< [s] > 0: time attached to each step in the table
  long max_steps = 2000000;          ///< refuse to run longer (std::runtime_error)
  /// 9 x 6: joint-torque variation per contact wrench (eq 13-14 with the grasp's matrices).
  Eigen::MatrixXd force_to_torque = Eigen::MatrixXd::Zero(9, 6);
};

enum class TestDataPhase { kCoarse = 0, kFine = 1, kRotating = 2, kPenetrating = 3 };

struct TestDataTable {
  std::vector<double> t, x, y, depth, rotation, force;  ///< [s, m, m, m, rad, N]
  std::vector<int> phase;                               ///< TestDataPhase codes
  std::vector<Eigen::Matrix<double, 9, 1>> dgama;       ///< [N*m]
  bool centred = false;   ///< the centre was reached (force <= centre_force_ratio F_C)
  bool inserted = false;  ///< the required depth was reached with zero force
  int rows() const { return static_cast<int>(t.size()); }
};

/// Runs the trajectory from `start` (bolt centre relative to the hole) and `start_rotation`.
/// Throws DiagramError for options out of range (naming the field).
TestDataTable GenerateTestData(const TestDataOptions& options, const Eigen::Vector2d& start,
                               double start_rotation = 0.0);

/// Column names of the CSV: t, x, y, depth, rotation, force, phase, dGama_1 .. dGama_9.
std::vector<std::string> TestDataColumns();

/// Writes `table` as CSV with the header TestDataColumns(), atomically: to "<file>.tmp" first,
/// then renamed over `file`. Throws std::runtime_error naming the file on failure.
void WriteTestDataCsv(const TestDataTable& table, const std::filesystem::path& file);

}  // namespace handsim::assembly
