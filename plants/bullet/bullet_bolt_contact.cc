#include "plants/bullet/bullet_bolt_contact.h"

#include <cmath>
#include <cstring>

namespace handsim {

BoltPlateContact::BoltPlateContact(const BoltPlateGeometry& geometry) : geometry_(geometry) {
  ValidateBoltPlateGeometry(geometry, "BoltPlateContact");
  bolt_ = contact_geometry_.AddBody("bolt", MakeBoltShape(geometry));
  plate_ = contact_geometry_.AddBody("plate", MakePlateShape(geometry));
}

Pose BoltPlateContact::BoltPose(double x, double y, double height, double rotation) const {
  Pose pose;
  pose.position = Eigen::Vector3d(x, y, height);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(rotation, Eigen::Vector3d::UnitZ()));
  return pose;
}

double BoltPlateContact::Evaluate(const BoltState& s, const CompliantContactParameters& law,
                                  BoltContactResult* result) const {
  const Pose pose = BoltPose(s.x, s.y, s.height, s.rotation);
  const Eigen::Vector3d velocity(s.vx, s.vy, s.height_rate);
  double vertical = 0;
  *result = BoltContactResult();
  result->height = s.height;
  result->failures =
      contact_geometry_.ForEachContact(bolt_, pose, plate_, Pose(), [&](const ContactPoint& c) {
        vertical += law.stiffness * c.depth * c.normal.z();
        // The plate does not move and the bolt's spin is not an input: v_rel is the bolt's
        // translation velocity.
        const ContactForce f = CompliantContactForce(c, velocity, law);
        result->force += f.normal_force * c.normal.z();
        result->wrench.head<3>() += f.force;
        result->wrench.tail<3>() += (c.point - pose.position).cross(f.force);
        ++result->contacts;
      });
  return vertical;
}

BoltContactResult BoltPlateContact::AtHeight(const BoltState& s,
                                             const CompliantContactParameters& law) const {
  BoltContactResult result;
  Evaluate(s, law, &result);
  result.supported = result.force > 0;
  return result;
}

BoltContactResult BoltPlateContact::Pressed(const BoltState& s, double pressing_force,
                                            const CompliantContactParameters& law) const {
  const double bottom = -geometry_.plate_thickness;
  BoltState q = s;
  q.height = 0;
  q.height_rate = 0;
  BoltContactResult trial;
  if (!(pressing_force > 0)) {  // nothing presses: the bolt just touches the surface
    Evaluate(q, law, &trial);
    return trial;
  }
  // g(z) = sum k depth n_z - F_C falls as the bolt rises; bracket its root, then regula falsi.
  const auto g = [&](double z) {
    q.height = z;
    return Evaluate(q, law, &trial) - pressing_force;
  };
  // Lower the bolt from the surface (nothing lies above z = 0, so g(0) = -F_C): in steps of a
  // quarter of one contact's resting depth F_C / k down to twice that depth, then doubling to
  // the plate's underside; the first height with g >= 0 brackets the root. The fine steps near
  // the surface matter because g need not fall monotonically: a contact whose horizontal overlap
  // is smaller than its depth turns its normal sideways and stops carrying the bolt.
  const double step =
      std::max(0.25 * pressing_force / law.stiffness, 1e-12 * geometry_.bolt_radius);
  double z_hi = 0, g_hi = -pressing_force;
  double z_lo = -step;
  double g_lo = g(z_lo);
  // Nothing under the bolt near the surface and nothing at the underside: it drops through.
  if (g_lo < 0 && trial.contacts == 0) {
    g_lo = g(bottom);
    if (g_lo < 0 && trial.contacts == 0) {
      trial.supported = false;
      return trial;
    }
    g_lo = g(z_lo);
  }
  while (g_lo < 0 && z_lo > bottom) {
    z_hi = z_lo;
    g_hi = g_lo;
    z_lo = std::max(z_lo > -7.5 * step ? z_lo - step : 2 * z_lo, bottom);
    g_lo = g(z_lo);
  }
  if (g_lo < 0) {  // sunk to the underside without enough vertical support
    trial.supported = false;
    return trial;
  }
  if (g_lo == 0) {  // trial holds the result at z_lo
    trial.supported = true;
    return trial;
  }
  BoltContactResult best;
  double best_g = kInfinity;
  int side = 0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double z = (z_lo * g_hi - z_hi * g_lo) / (g_hi - g_lo);
    if (!(z > z_lo && z < z_hi)) z = 0.5 * (z_lo + z_hi);
    const double gz = g(z);
    if (std::abs(gz) < best_g) {
      best_g = std::abs(gz);
      best = trial;
    }
    if (best_g <= 1e-10 * pressing_force || z_hi - z_lo <= 1e-9 * step) break;
    // Illinois: halve the weight of an end that stays, so the bracket closes from both sides.
    if (gz >= 0) {
      z_lo = z;
      g_lo = gz;
      if (side > 0) g_hi *= 0.5;
      side = 1;
    } else {
      z_hi = z;
      g_hi = gz;
      if (side < 0) g_lo *= 0.5;
      side = -1;
    }
  }
  best.supported = true;
  return best;
}

Matrix BoltForceMap(const BoltPlateContact& model, const Vector& xs, const Vector& ys,
                    double rotation, double pressing_force, const CompliantContactParameters& law) {
  Matrix map(xs.size(), ys.size());
  BoltState s;
  s.rotation = rotation;
  for (Eigen::Index i = 0; i < xs.size(); ++i)
    for (Eigen::Index j = 0; j < ys.size(); ++j) {
      s.x = xs[i];
      s.y = ys[j];
      map(i, j) = model.Pressed(s, pressing_force, law).force;
    }
  return map;
}

BulletBoltContact::BulletBoltContact(const BoltPlateGeometry& geometry, BoltContactMode mode,
                                     const CompliantContactParameters& law, double pressing_force)
    : model_(std::make_shared<const BoltPlateContact>(geometry)), mode_(mode) {
  ValidateCompliantContactParameters(law, "BulletBoltContact");
  position_ = DeclareVectorInputPort("position", 2).index();
  rotation_ = DeclareVectorInputPort("rotation", 1).index();
  velocity_ = DeclareVectorInputPort("velocity", 2).index();
  if (mode == BoltContactMode::kHeightInput) {
    height_ = DeclareVectorInputPort("height", 1).index();
    height_rate_ = DeclareVectorInputPort("height_rate", 1).index();
  }
  if (mode == BoltContactMode::kPressingForceInput)
    pressing_force_input_ = DeclareVectorInputPort("pressing_force", 1).index();
  DeclareVectorOutputPort("force", 1, &BulletBoltContact::CalcForce);
  DeclareVectorOutputPort("wrench", 6, &BulletBoltContact::CalcWrench);
  if (mode != BoltContactMode::kHeightInput)
    DeclareVectorOutputPort("height", 1, &BulletBoltContact::CalcHeight);
  if (mode == BoltContactMode::kPressingForce) {
    pressing_force_ = DeclareNumericParameter("pressing_force", pressing_force, "N", 0, 1e6,
                                              "force pressing the bolt onto the plate");
  }
  DeclareContactLawParameters(law);
  memo_ = DeclareRecord<Memo>(Memo());
}

BoltContactResult BulletBoltContact::Evaluate(const Context& context) const {
  BoltState s;
  const ConstVectorView position = EvalVectorInput(context, position_);
  const ConstVectorView velocity = EvalVectorInput(context, velocity_);
  s.x = position[0];
  s.y = position[1];
  s.rotation = EvalVectorInput(context, rotation_)[0];
  s.vx = velocity[0];
  s.vy = velocity[1];
  const CompliantContactParameters law = GetLaw(context);
  if (mode_ == BoltContactMode::kHeightInput) {
    s.height = EvalVectorInput(context, height_)[0];
    s.height_rate = EvalVectorInput(context, height_rate_)[0];
    return model_->AtHeight(s, law);
  }
  return model_->Pressed(s, PressingForce(context), law);
}

double BulletBoltContact::PressingForce(const Context& context) const {
  return mode_ == BoltContactMode::kPressingForceInput
             ? EvalVectorInput(context, pressing_force_input_)[0]
             : context.get_numeric_parameter_scalar(pressing_force_);
}

const BoltContactResult& BulletBoltContact::Solve(const Context& context) const {
  double key[12] = {};
  const ConstVectorView position = EvalVectorInput(context, position_);
  const ConstVectorView velocity = EvalVectorInput(context, velocity_);
  key[0] = position[0];
  key[1] = position[1];
  key[2] = EvalVectorInput(context, rotation_)[0];
  key[3] = velocity[0];
  key[4] = velocity[1];
  if (mode_ == BoltContactMode::kHeightInput) {
    key[5] = EvalVectorInput(context, height_)[0];
    key[6] = EvalVectorInput(context, height_rate_)[0];
  } else {
    key[7] = PressingForce(context);
  }
  const CompliantContactParameters law = GetLaw(context);
  key[8] = law.stiffness;
  key[9] = law.damping;
  key[10] = law.friction;
  key[11] = law.slip_speed;
  Memo& memo = context.get_mutable_record<Memo>(memo_);
  if (memo.valid && std::memcmp(memo.key, key, sizeof(key)) == 0) return memo.result;
  memo.result = Evaluate(context);
  std::memcpy(memo.key, key, sizeof(key));
  memo.valid = true;
  return memo.result;
}

void BulletBoltContact::CalcForce(const Context& context, VectorView y) const {
  y[0] = Solve(context).force;
}

void BulletBoltContact::CalcWrench(const Context& context, VectorView y) const {
  y = Solve(context).wrench;
}

void BulletBoltContact::CalcHeight(const Context& context, VectorView y) const {
  y[0] = Solve(context).height;
}

}  // namespace handsim
