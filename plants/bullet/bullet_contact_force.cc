#include "plants/bullet/bullet_contact_force.h"

#include <cctype>
#include <set>

namespace handsim {

BulletContactForce::BulletContactForce(std::vector<ContactBody> bodies,
                                       const CompliantContactParameters& law) {
  ValidateCompliantContactParameters(law, "BulletContactForce");
  auto geometry = std::make_shared<ContactGeometry>();
  std::set<std::string> names;
  for (const ContactBody& body : bodies) {
    bool good = !body.name.empty();
    for (char ch : body.name)
      good = good && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    if (!good)
      throw DiagramError("BulletContactForce: body name '" + body.name +
                         "' is not allowed: use letters, digits and '_'");
    if (!names.insert(body.name).second)
      throw DiagramError("BulletContactForce: two bodies are called '" + body.name + "'");
    const int index = geometry->AddBody(body.name, body.shape);
    fixed_pose_.push_back(body.pose);
    if (body.fixed) {
      pose_port_.push_back(InputPortIndex());
      twist_port_.push_back(InputPortIndex());
      continue;
    }
    moving_.push_back(index);
    pose_port_.push_back(DeclareVectorInputPort(body.name + "_pose", 7).index());
    twist_port_.push_back(DeclareVectorInputPort(body.name + "_twist", 6).index());
  }
  if (moving_.empty())
    throw DiagramError("BulletContactForce: at least one body must be moving (fixed = false)");
  geometry_ = std::move(geometry);
  for (int i = 0; i < num_moving_bodies(); ++i) {
    DeclareVectorOutputPort(
        bodies[moving_[i]].name + "_wrench", 6,
        [this, i](const Context& context, VectorView y) { CalcWrench(i, context, y); });
  }
  DeclareContactLawParameters(law);
}

void BulletContactForce::CalcWrench(int moving, const Context& context, VectorView wrench) const {
  const CompliantContactParameters law = GetLaw(context);
  const int self = moving_[moving];
  const Pose pose = PoseFromVector(EvalVectorInput(context, pose_port_[self]).data());
  const ConstVectorView twist = EvalVectorInput(context, twist_port_[self]);
  const Eigen::Vector3d v = twist.head<3>(), w = twist.tail<3>();
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int other = 0; other < geometry_->num_bodies(); ++other) {
    if (other == self) continue;
    Pose other_pose = fixed_pose_[other];
    Eigen::Vector3d other_v = Eigen::Vector3d::Zero(), other_w = Eigen::Vector3d::Zero();
    if (pose_port_[other].is_valid()) {
      other_pose = PoseFromVector(EvalVectorInput(context, pose_port_[other]).data());
      const ConstVectorView t = EvalVectorInput(context, twist_port_[other]);
      other_v = t.head<3>();
      other_w = t.tail<3>();
    }
    geometry_->ForEachContact(self, pose, other, other_pose, [&](const ContactPoint& c) {
      const Eigen::Vector3d r = c.point - pose.position;
      const Eigen::Vector3d relative =
          v + w.cross(r) - other_v - other_w.cross(c.point - other_pose.position);
      const ContactForce f = CompliantContactForce(c, relative, law);
      force += f.force;
      moment += r.cross(f.force);
    });
  }
  wrench.head<3>() = force;
  wrench.tail<3>() = moment;
}

}  // namespace handsim
