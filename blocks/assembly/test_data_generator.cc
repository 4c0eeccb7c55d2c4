#include "blocks/assembly/test_data_generator.h"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "blocks/assembly/assembly_strategy.h"
#include "framework/check.h"

namespace handsim::assembly {

namespace {

// Appends rows while the bolt moves; keeps the current pose.
class Recorder {
 public:
  Recorder(const TestDataOptions& o, TestDataTable* table, Eigen::Vector2d p, double rotation)
      : o_(o), table_(table), p_(p), rotation_(rotation) {}

  double SurfaceForce(const Eigen::Vector2d& p) const {
    return EdgeContactForce(o_.contact.pressing_force, o_.contact.hole_radius, p.norm());
  }
  double GrooveForce() const { return NormalContactForce(o_.contact, p_.x(), p_.y(), rotation_); }

  /// Moves to `p` on the surface; returns the force there.
  double MoveTo(const Eigen::Vector2d& p, TestDataPhase phase) {
    const Eigen::Vector2d v = (p - p_) / o_.time_step;
    p_ = p;
    const double f = SurfaceForce(p_);
    Append(f, v, phase);
    return f;
  }
  double Record(double force, TestDataPhase phase) {
    Append(force, Eigen::Vector2d::Zero(), phase);
    return force;
  }
  const Eigen::Vector2d& position() const { return p_; }
  double& rotation() { return rotation_; }
  double& depth() { return depth_; }

 private:
  void Append(double f, const Eigen::Vector2d& v, TestDataPhase phase) {
    if (table_->rows() >= o_.max_steps)
      throw std::runtime_error("GenerateTestData: more than max_steps steps");
    table_->t.push_back(table_->rows() * o_.time_step);
    table_->x.push_back(p_.x());
    table_->y.push_back(p_.y());
    table_->depth.push_back(depth_);
    table_->rotation.push_back(rotation_);
    table_->force.push_back(f);
    table_->phase.push_back(static_cast<int>(phase));
    const Wrench w = ContactWrench(f, o_.contact.friction_coefficient, v, o_.contact.slip_velocity);
    table_->dgama.push_back(o_.force_to_torque * w);
  }
  const TestDataOptions& o_;
  TestDataTable* table_;
  Eigen::Vector2d p_;
  double rotation_;
  double depth_ = 0;
};

// Steps along `dir` (or against it, if the first step raises the force) while the force falls;
// ends back on the lowest point.
void LineMinimum(Recorder* rec, Eigen::Vector2d dir, double h) {
  const Eigen::Vector2d start = rec->position();
  const double f0 = rec->SurfaceForce(start);
  double best = f0;
  Eigen::Vector2d best_p = start;
  for (int attempt = 0; attempt < 2; ++attempt) {
    Eigen::Vector2d p = best_p;
    bool improved = false;
    while (true) {
      const double f = rec->MoveTo(p + h * dir, TestDataPhase::kFine);
      if (f < best) {
        best = f;
        p += h * dir;
        best_p = p;
        improved = true;
      } else {
        rec->MoveTo(best_p, TestDataPhase::kFine);  // the force rose: back to the minimum
        break;
      }
    }
    if (improved) return;
    dir = -dir;  // the first step raised the force: the other way
  }
}

}  // namespace

TestDataTable GenerateTestData(const TestDataOptions& o, const Eigen::Vector2d& start,
                               double start_rotation) {
  constexpr std::string_view kFunction = "GenerateTestData";
  CheckHoleContactParameters(o.contact, kFunction);
  HANDSIM_THROW_UNLESS(o.contact.pressing_force > 0, kFunction,
                       "option contact.pressing_force must be > 0");
  HANDSIM_THROW_UNLESS(o.e_max > 0, kFunction, "option e_max must be > 0");
  HANDSIM_THROW_UNLESS(o.square_spacing > 0, kFunction, "option square_spacing must be > 0");
  HANDSIM_THROW_UNLESS(o.coarse_step > 0, kFunction, "option coarse_step must be > 0");
  HANDSIM_THROW_UNLESS(o.fine_step > 0, kFunction, "option fine_step must be > 0");
  HANDSIM_THROW_UNLESS(o.min_step > 0, kFunction, "option min_step must be > 0");
  HANDSIM_THROW_UNLESS(o.centre_force_ratio > 0 && o.centre_force_ratio < 1, kFunction,
                       "option centre_force_ratio must be in (0, 1)");
  HANDSIM_THROW_UNLESS(o.zero_force_ratio > 0 && o.zero_force_ratio < 1, kFunction,
                       "option zero_force_ratio must be in (0, 1)");
  HANDSIM_THROW_UNLESS(o.rotation_step > 0, kFunction, "option rotation_step must be > 0");
  HANDSIM_THROW_UNLESS(o.depth_step > 0, kFunction, "option depth_step must be > 0");
  HANDSIM_THROW_UNLESS(o.required_depth > 0, kFunction, "option required_depth must be > 0");
  HANDSIM_THROW_UNLESS(o.time_step > 0, kFunction, "option time_step must be > 0");
  HANDSIM_THROW_UNLESS(o.force_to_torque.rows() == 9 && o.force_to_torque.cols() == 6, kFunction,
                       "option force_to_torque must be 9 x 6");
  const double fc = o.contact.pressing_force;

  TestDataTable table;
  Recorder rec(o, &table, start, start_rotation);
  // 1. Coarse: the square path around the start until the force drops (the hole's edge).
  double f = rec.MoveTo(start, TestDataPhase::kCoarse);
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  for (double s = 0; f >= fc;) {
    s += o.coarse_step;
    const SearchPathSample here = SearchPathPoint(s, o.square_spacing, o.e_max);
    if (here.finished) return table;  // no hole within e_max
    direction = here.direction;
    f = rec.MoveTo(start + here.point, TestDataPhase::kCoarse);
  }
  // 2. Fine: line minima along and across, refined until the centre.
  for (double h = o.fine_step; h >= o.min_step && f > o.centre_force_ratio * fc; h /= 2) {
    LineMinimum(&rec, direction, h);
    LineMinimum(&rec, Eigen::Vector2d(-direction.y(), direction.x()), h);
    f = rec.SurfaceForce(rec.position());
  }
  table.centred = f <= o.centre_force_ratio * fc;
  if (!table.centred) return table;
  // 3. Penetration: the groove decides; rotate (depth held) until the force is zero again.
  f = rec.Record(rec.GrooveForce(), TestDataPhase::kPenetrating);
  const double full_turn = 2 * M_PI / o.contact.groove_count;
  for (double turned = 0; f > o.zero_force_ratio * fc; turned += o.rotation_step) {
    if (turned > full_turn + o.rotation_step) return table;  // cannot align (tolerances)
    rec.rotation() += o.rotation_step;
    f = rec.Record(rec.GrooveForce(), TestDataPhase::kRotating);
  }
  while (rec.depth() < o.required_depth) {
    rec.depth() = std::min(rec.depth() + o.depth_step, o.required_depth);
    f = rec.Record(rec.GrooveForce(), TestDataPhase::kPenetrating);
  }
  table.inserted = f <= o.zero_force_ratio * fc;
  return table;
}

std::vector<std::string> TestDataColumns() {
  std::vector<std::string> names = {"t", "x", "y", "depth", "rotation", "force", "phase"};
  for (int j = 1; j <= 9; ++j) names.push_back("dGama_" + std::to_string(j));
  return names;
}

void WriteTestDataCsv(const TestDataTable& table, const std::filesystem::path& file) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("WriteTestDataCsv: cannot write " + tmp.string());
    out.precision(17);
    const std::vector<std::string> names = TestDataColumns();
    for (size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << names[i];
    out << '\n';
    for (int r = 0; r < table.rows(); ++r) {
      out << table.t[r] << ',' << table.x[r] << ',' << table.y[r] << ',' << table.depth[r] << ','
          << table.rotation[r] << ',' << table.force[r] << ',' << table.phase[r];
      for (int j = 0; j < 9; ++j) out << ',' << table.dgama[r][j];
      out << '\n';
    }
    out.flush();
    if (!out) throw std::runtime_error("WriteTestDataCsv: failed writing " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec)
    throw std::runtime_error("WriteTestDataCsv: cannot rename " + tmp.string() + " to " +
                             file.string() + ": " + ec.message());
}

}  // namespace handsim::assembly
