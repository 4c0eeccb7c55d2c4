#include "plants/robots/fingertip_contact.h"

#include <string>

#include "framework/check.h"

namespace handsim {

FingertipContact::FingertipContact(const FingertipContactOptions& o)
    : num_tips_(static_cast<int>(o.fingertips.size())) {
  if (num_tips_ < 1) throw DiagramError("FingertipContact: give at least one fingertip");
  HANDSIM_THROW_UNLESS(o.tip_radius > 0, *this,
                       "tip_radius must be > 0 m, got " + FormatNumber(o.tip_radius));
  ValidateCompliantContactParameters(o.law, "FingertipContact");
  DeclareContactLawParameters(o.law);
  object_body_ = geometry_.AddBody("object", o.object);
  for (const std::string& tip : o.fingertips) {
    tip_bodies_.push_back(geometry_.AddBody(tip, Shape::Sphere(o.tip_radius)));
    DeclareVectorInputPort(tip + "_position", 3);
    DeclareVectorInputPort(tip + "_velocity", 6);
  }
  DeclareVectorInputPort("object_pose", 7);
  DeclareVectorInputPort("object_velocity", 6);
  const OutputPort& all =
      DeclareVectorOutputPort("contacts", 10 * num_tips_ + 6, &FingertipContact::CalcContacts);
  for (int i = 0; i < num_tips_; ++i) {
    const std::string& tip = o.fingertips[i];
    DeclareVectorOutputSlice("wrench_" + tip, all, 10 * i, 6);
    DeclareVectorOutputSlice("force_" + tip, all, 10 * i, 3);
    DeclareVectorOutputSlice("point_" + tip, all, 10 * i + 6, 3);
    DeclareVectorOutputSlice("normal_force_" + tip, all, 10 * i + 9, 1);
  }
  DeclareVectorOutputSlice("object_wrench", all, 10 * num_tips_, 6);
}

void FingertipContact::CalcContacts(const Context& context, VectorView y) const {
  const CompliantContactParameters law = GetLaw(context);
  const ConstVectorView object_pose = EvalVectorInput(context, InputPortIndex(2 * num_tips_));
  const ConstVectorView object_velocity =
      EvalVectorInput(context, InputPortIndex(2 * num_tips_ + 1));
  const Pose object = PoseFromVector(object_pose.data());
  const Eigen::Vector3d vo = object_velocity.head<3>(), wo = object_velocity.tail<3>();
  y.setZero();
  Eigen::Vector3d object_force = Eigen::Vector3d::Zero(), object_torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < num_tips_; ++i) {
    const ConstVectorView p = EvalVectorInput(context, InputPortIndex(2 * i));
    const ConstVectorView v = EvalVectorInput(context, InputPortIndex(2 * i + 1));
    Pose tip;
    tip.position = p;
    const Eigen::Vector3d vt = v.head<3>(), wt = v.tail<3>();
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    Eigen::Vector3d point = tip.position;
    double normal = 0;
    geometry_.ForEachContact(tip_bodies_[i], tip, object_body_, object, [&](const ContactPoint& c) {
      // Velocities of the two material points at the contact.
      const Eigen::Vector3d va = vt + wt.cross(c.point - tip.position);
      const Eigen::Vector3d vb = vo + wo.cross(c.point - object.position);
      const ContactForce f = CompliantContactForce(c, va - vb, law);
      force += f.force;
      torque += (c.point - tip.position).cross(f.force);
      object_force -= f.force;
      object_torque -= (c.point - object.position).cross(f.force);
      normal += f.normal_force;
      point = c.point;
    });
    y.segment<3>(10 * i) = force;
    y.segment<3>(10 * i + 3) = torque;
    y.segment<3>(10 * i + 6) = point;
    y[10 * i + 9] = normal;
  }
  y.segment<3>(10 * num_tips_) = object_force;
  y.segment<3>(10 * num_tips_ + 3) = object_torque;
}

}  // namespace handsim
