// The environment force of paper 000's bolt insertion from real contact geometry: the grooved bolt
// of bolt_plate_geometry.h against the holed plate, with Bullet's GJK/EPA and the compliant law.
// BoltPlateContact is the model (immutable, shareable); BulletBoltContact wraps it as a block
// whose ports match the analytic EnvironmentContactForce of eq 17-20 ("position", "rotation",
// "velocity" in; "force", "wrench" out), so that a diagram can use either.
//
// Pressing mode (the analytic block's inputs): the bolt is pressed down with F_C and its height is
// not an input, so the block finds it quasi-statically -- the tip height where the vertical part
// of the contact spring forces equals F_C. A bolt with no support down to the plate's underside
// (centred with the key over the slot) has dropped in: force 0.
// Height mode: the bolt's tip height and its rate are inputs (a plant with a vertical degree of
// freedom), and the force is the compliant law at that height. The contact layer is about F / k
// thick: an adaptive integrator needs a max_step below (F / k) / (approach speed), or it can step
// over the plate's surface (and fall through) in one step.
//
// Wrench convention: the contact force on the bolt and its moment about the bolt's tip centre,
// in the plate frame: [F_x, F_y, F_z, M_x, M_y, M_z]; F_z > 0 pushes the bolt up, friction opposes
// the bolt's planar velocity. "force" is the vertical part of the normal forces, sum f_n n_z: the
// surface's normal reaction of eq 20. In pressing mode it is F_C whenever the plate carries the
// bolt, except that contacts with tilted normals (on an edge) add their damping force from the
// planar velocity.
#pragma once

#include <memory>

#include "framework/leaf_system.h"
#include "plants/bullet/bolt_plate_geometry.h"
#include "plants/bullet/compliant_contact_system.h"
#include "plants/bullet/contact_geometry.h"

namespace handsim {

/// Where the bolt is and how it moves, in the plate frame.
struct BoltState {
  double x = 0, y = 0;     ///< tip centre relative to the hole centre [m]
  double rotation = 0;     ///< about the bolt axis [rad]; the key faces the slot at 0
  double height = 0;       ///< tip height above the plate's top surface [m] (height mode)
  double vx = 0, vy = 0;   ///< planar velocity [m/s]
  double height_rate = 0;  ///< [m/s] (height mode)
};

struct BoltContactResult {
  double force = 0;  ///< sum of f_n n_z [N]
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  double height = 0;       ///< the tip height used [m]
  bool supported = false;  ///< pressing mode: the plate carries F_C
  int contacts = 0;        ///< touching pairs of convex pieces
  int failures = 0;        ///< piece pairs where GJK/EPA failed (treated as apart)
};

class BoltPlateContact {
 public:
  /// Throws DiagramError (see ValidateBoltPlateGeometry) for bad sizes.
  explicit BoltPlateContact(const BoltPlateGeometry& geometry);
  const BoltPlateGeometry& geometry() const { return geometry_; }
  const ContactGeometry& contact_geometry() const { return contact_geometry_; }
  int bolt() const { return bolt_; }
  int plate() const { return plate_; }
  /// The bolt's pose in the plate frame.
  Pose BoltPose(double x, double y, double height, double rotation) const;

  /// The compliant law at the bolt's height `s.height`.
  BoltContactResult AtHeight(const BoltState& s, const CompliantContactParameters& law) const;
  /// Quasi-static pressing with `pressing_force` [N] (s.height and s.height_rate are ignored):
  /// the highest tip height where sum k depth n_z = pressing_force (lowering the bolt from the
  /// surface), found by regula falsi to 1e-10 relative; the wrench there includes friction and
  /// damping from the planar velocity. Where that sum jumps across F_C (a contact's normal flips
  /// from vertical to sideways as it deepens) the result is at the jump and its force is off F_C
  /// by the rest of the jump (0.4 % at worst over bench/bullet_contact's 2248 map points).
  /// Unsupported: the result at the plate's underside, supported = false.
  BoltContactResult Pressed(const BoltState& s, double pressing_force,
                            const CompliantContactParameters& law) const;

 private:
  // The static vertical force sum k depth n_z and, if `result`, the full law.
  double Evaluate(const BoltState& s, const CompliantContactParameters& law,
                  BoltContactResult* result) const;
  BoltPlateGeometry geometry_;
  ContactGeometry contact_geometry_;
  int bolt_ = -1, plate_ = -1;
};

/// The pressing-mode normal force ("force") over a grid: element (i, j) at x = xs[i], y = ys[j],
/// bolt at rest with rotation `rotation`.
Matrix BoltForceMap(const BoltPlateContact& model, const Vector& xs, const Vector& ys,
                    double rotation, double pressing_force, const CompliantContactParameters& law);

/// kPressingForce: quasi-static pressing with the parameter "pressing_force"; kPressingForceInput:
/// the same with the force from an input "pressing_force" (a controller's force command, so that
/// one parameter -- the controller's -- sets it); kHeightInput: the tip height is an input.
enum class BoltContactMode { kPressingForce, kHeightInput, kPressingForceInput };

class BulletBoltContact final : public CompliantContactSystem {
 public:
  /// Inputs "position" (2) [m], "rotation" (1) [rad], "velocity" (2) [m/s] (the bolt tip centre
  /// relative to the hole centre, plate frame); height mode adds "height" (1) [m] and
  /// "height_rate" (1) [m/s], pressing-input mode "pressing_force" (1) [N] (<= 0: no pressing).
  /// Outputs "force" (1) [N], "wrench" (6) [N, N*m] (convention above) and, in pressing mode,
  /// "height" (1) [m]: the quasi-static tip height (-plate_thickness once dropped in), in both
  /// pressing modes. All outputs are direct feedthrough. Parameters: "pressing_force" (F_C) [N] [0,
  /// 1e6] (kPressingForce only), "stiffness" [N/m] (0, 1e12], "damping" [N*s/m] [0, 1e9],
  /// "friction_coefficient" [1] [0, 10], "slip_velocity" [m/s] (0, 10]. The geometry's sizes are
  /// construction arguments (the Bullet shapes are built once and shared by every Context); bad
  /// sizes throw DiagramError.
  explicit BulletBoltContact(const BoltPlateGeometry& geometry = {},
                             BoltContactMode mode = BoltContactMode::kPressingForce,
                             const CompliantContactParameters& law = {},
                             double pressing_force = 10.0);

  BoltContactMode mode() const { return mode_; }
  const BoltPlateContact& model() const { return *model_; }
  /// The result for the inputs and parameters in `context` (what the outputs show).
  BoltContactResult Evaluate(const Context& context) const;

 private:
  // The outputs share one solve per evaluation through a memo kept in a Record: it holds the
  // exact inputs and parameters of the last solve and its result, so it can only repeat a result
  // for bit-identical arguments and never changes what an output shows.
  struct Memo {
    bool valid = false;
    double key[12] = {};
    BoltContactResult result;
  };
  const BoltContactResult& Solve(const Context& context) const;
  double PressingForce(const Context& context) const;  ///< F_C [N], from the parameter or input
  void CalcForce(const Context& context, VectorView y) const;
  void CalcWrench(const Context& context, VectorView y) const;
  void CalcHeight(const Context& context, VectorView y) const;

  std::shared_ptr<const BoltPlateContact> model_;
  BoltContactMode mode_;
  InputPortIndex position_, rotation_, velocity_, height_, height_rate_, pressing_force_input_;
  ParameterIndex pressing_force_;
  RecordIndex memo_;
};

}  // namespace handsim
