// ThreeFingerBoltGrasp: the compliant grasping model (blocks/stiffness/grasp_stiffness.h, paper
// 000 eq 1-16) of paper 000's three-finger hand holding the grooved bolt, with chosen dimensions:
// the hand's geometry, which the stiffness model itself does not know.
#pragma once

#include "blocks/stiffness/grasp_stiffness.h"

namespace handsim::assembly {

using stiffness::HandStiffnessModel;

/// Aluminium alloy (chosen values for the links of ThreeFingerBoltGrasp).
inline constexpr double kAluminiumYoungsModulus = 70e9;  ///< [Pa]
inline constexpr double kAluminiumShearModulus = 26e9;   ///< [Pa]

/// The chosen dimensions of ThreeFingerBoltGrasp (the paper gives only the link lengths).
struct BoltGraspDimensions {
  static constexpr double kBoltRadius = 0.010;  ///< contact radius on the shank (M20) [m]
  static constexpr double kLinkLengths[3] = {0.045, 0.030, 0.025};  ///< l1, l2, l3 [m]
  static constexpr double kLinkDiameter = 0.008;                    ///< solid aluminium rods [m]
  static constexpr double kFingerAzimuths[3] = {90, 210, 330};      ///< about z from x [deg]
  /// Angle of each link from +z, positive towards the bolt axis [deg].
  static constexpr double kLinkInclinations[3] = {0, -30, 90};
};

/// A three-finger hand holding a bolt (paper 000, Fig 2) in a fingertip pinch, with chosen
/// dimensions (BoltGraspDimensions):
///  - Object frame C: origin on the bolt axis in the plane of the three contacts, z along the
///    bolt axis towards its tip (the insertion direction; the palm is on the -z side), x and y
///    across it. The bolt tip is not part of the model (StiffnessSubsystem places it).
///  - Finger i (i = 0, 1, 2) lies in the vertical plane at azimuth psi_i = 90, 210, 330 deg; with
///    e_r = (cos psi, sin psi, 0) and e_t = (-sin psi, cos psi, 0), its contact point is
///    kBoltRadius * e_r (finger 0 touches the bolt on +y, fingers 1 and 2 on the -y side).
///  - Links l1, l2, l3 = 0.045, 0.030, 0.025 m from the palm to the fingertip: l1 parallel to the
///    bolt (+z), l2 inclined 30 deg outwards from +z, l3 horizontal towards the bolt axis
///    (-e_r), so the fingertip pad presses along l3 and the finger roots (joints 1) are 20 mm from
///    the axis, 71 mm above the contacts.
///  - Joint 1 at the root of l1 turns about -e_r (abduction: moves the tip along e_t); joints 2
///    and 3 at the roots of l2 and l3 turn about e_t (flexion in the finger plane: joint 2 moves
///    the tip mostly along e_r, joint 3 along z). Joint stiffness order: finger 0 joints 1-3,
///    finger 1 joints 1-3, finger 2 joints 1-3.
///  - Fingertip frame D_i: origin at the contact point, axes a = b x c, b = z of C, c = -e_r (the
///    inward contact normal). Jacobian: 6 x 3 in D_i, from these joint axes and positions.
///  - Link frames O_i: at each link's distal end, x along the link (root to tip), z = e_t,
///    y = z x x.
///  - Links: solid aluminium rods of diameter 8 mm (E = 70 GPa, G = 26 GPa).
///  - Point contacts with friction.
HandStiffnessModel ThreeFingerBoltGrasp();

}  // namespace handsim::assembly
