// IndegAmplifier against hand computation: per-channel gains and offsets on a shared or a
// per-channel signal, the degree-to-radian conversion of a signal in degrees, parameters changed
// in the context, and the sizes it refuses.
#include "blocks/assembly/indeg_amplifier.h"

#include <catch2/catch.hpp>
#include <numbers>

using namespace handsim;
using namespace handsim::assembly;
using Catch::Contains;

TEST_CASE("one signal drives nine joints through their own gains and offsets") {
  IndegAmplifierOptions o;
  o.torque_gain = Vector::LinSpaced(9, 0.1, 0.9);  // 0.1, 0.2, ..., 0.9 N*m per unit
  o.torque_offset = Vector::Constant(1, 0.05);
  o.angle_gain = Vector::LinSpaced(9, -1.0, 1.0);  // -1, -0.75, ..., 1 rad per unit
  o.angle_offset = Vector::LinSpaced(9, 0.0, 0.8);
  IndegAmplifier amp(o);
  REQUIRE(amp.channels() == 9);
  CHECK(amp.get_input_port("signal").size() == 1);
  CHECK(amp.get_output_port("torque").size() == 9);
  CHECK(amp.get_output_port("angle").size() == 9);
  auto context = amp.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 0.5));
  const Vector torque = amp.get_output_port("torque").Eval(*context);
  const Vector angle = amp.get_output_port("angle").Eval(*context);
  for (int j = 0; j < 9; ++j) {
    INFO("channel " << j);
    CHECK(torque[j] == Approx(0.1 * (j + 1) * 0.5 + 0.05).epsilon(1e-14));
    CHECK(angle[j] == Approx((-1.0 + 0.25 * j) * 0.5 + 0.1 * j).margin(1e-15));
  }
  // Joint 4: 0.5 * 0.5 + 0.05 = 0.3 N*m, 0 * 0.5 + 0.4 = 0.4 rad.
  CHECK(torque[4] == Approx(0.3).epsilon(1e-14));
  CHECK(angle[4] == Approx(0.4).epsilon(1e-14));
}

TEST_CASE("a signal in degrees is converted to radians before the gains") {
  IndegAmplifierOptions o;
  o.channels = 3;
  o.signal_size = 3;
  o.signal_in_degrees = true;
  o.torque_gain = Eigen::Vector3d(2.0, 0.0, -1.0);  // N*m/rad
  o.angle_gain = Vector::Ones(1);                   // the angle passes through, in rad
  o.angle_offset = Eigen::Vector3d(0.0, 0.1, 0.0);
  IndegAmplifier amp(o);
  CHECK(amp.signal_in_degrees());
  CHECK(amp.get_parameter_spec(amp.GetParameterIndex("torque_gain")).unit == "N*m/rad");
  CHECK(amp.get_parameter_spec(amp.GetParameterIndex("angle_gain")).unit == "1");
  auto context = amp.CreateDefaultContext();
  context->FixInputPort(0, Eigen::Vector3d(90.0, 180.0, -45.0));
  const double pi = std::numbers::pi;
  const Vector angle = amp.get_output_port("angle").Eval(*context);
  CHECK(angle[0] == Approx(pi / 2).epsilon(1e-15));
  CHECK(angle[1] == Approx(pi + 0.1).epsilon(1e-15));
  CHECK(angle[2] == Approx(-pi / 4).epsilon(1e-15));
  const Vector torque = amp.get_output_port("torque").Eval(*context);
  CHECK(torque[0] == Approx(pi).epsilon(1e-15));
  CHECK(torque[1] == 0.0);
  CHECK(torque[2] == Approx(pi / 4).epsilon(1e-15));
}

TEST_CASE("the amplifier's gains are parameters that a context may change") {
  IndegAmplifier amp;
  CHECK(amp.get_parameter_spec(amp.GetParameterIndex("torque_gain")).unit == "N*m");
  CHECK(amp.get_parameter_spec(amp.GetParameterIndex("angle_gain")).unit == "rad");
  auto context = amp.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 2.0));
  // Defaults: unit gains, no offsets.
  CHECK(amp.get_output_port("torque").Eval(*context) == Vector::Constant(9, 2.0));
  context->SetNumericParameter(amp.GetParameterIndex("angle_offset"),
                               Matrix(Vector::Constant(9, -0.5)));
  CHECK(amp.get_output_port("angle").Eval(*context) == Vector::Constant(9, 1.5));
}

TEST_CASE("the amplifier refuses sizes that do not match its channels") {
  IndegAmplifierOptions o;
  o.channels = 0;
  CHECK_THROWS_WITH(IndegAmplifier(o), Contains("channels"));
  o = {};
  o.signal_size = 2;
  CHECK_THROWS_WITH(IndegAmplifier(o), Contains("signal_size"));
  o = {};
  o.torque_gain = Vector::Ones(4);
  CHECK_THROWS_WITH(IndegAmplifier(o), Contains("torque_gain") && Contains("1 or 9"));
}
