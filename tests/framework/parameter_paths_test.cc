// Parameters by dotted path through nested diagrams: lookup, closest-name suggestions, checks,
// and all-or-nothing application.
#include "framework/parameter_paths.h"

#include <catch2/catch.hpp>

#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"

using namespace handsim;
using Catch::Contains;

namespace {
class Motor final : public LeafSystem {
 public:
  Motor() {
    DeclareNumericParameter("Kt", 0.05, "N*m/A", 0.0, 10.0, "torque constant");
    DeclareNumericParameter("R", 2.0, "ohm", 1e-3, 1e3, "winding resistance");
    DeclareVectorOutputPort("y", 1, [](const Context&, VectorView y) { y[0] = 0; });
  }
};

std::unique_ptr<Diagram> Finger(const std::string& name) {
  DiagramBuilder b;
  b.AddNamedSystem<Motor>("motor");
  return b.Build(name);
}

std::unique_ptr<Diagram> Hand() {
  DiagramBuilder hand_b;
  hand_b.AddSystem(Finger("finger1"));
  hand_b.AddSystem(Finger("finger2"));
  auto hand = hand_b.Build("hand");
  DiagramBuilder b;
  b.AddSystem(std::move(hand));
  b.AddNamedSystem<Constant>("setpoint", 0.3, "rad");
  return b.Build("experiment");
}
}  // namespace

TEST_CASE("parameters are listed by dotted path through nested diagrams") {
  auto d = Hand();
  const auto params = ListParameters(*d);
  std::vector<std::string> paths;
  for (const auto& p : params) paths.push_back(p.path);
  CHECK(paths == std::vector<std::string>{"hand.finger1.motor.Kt", "hand.finger1.motor.R",
                                          "hand.finger2.motor.Kt", "hand.finger2.motor.R",
                                          "setpoint.value"});
  CHECK(FindParameter(params, "hand.finger2.motor.R").spec->unit == "ohm");
}

TEST_CASE("an unknown parameter path is refused with the closest existing paths") {
  auto d = Hand();
  const auto params = ListParameters(*d);
  CHECK_THROWS_WITH(FindParameter(params, "hand.finger1.motor.kt"),
                    Contains("unknown parameter 'hand.finger1.motor.kt'") &&
                        Contains("closest: hand.finger1.motor.Kt"));
  CHECK_THROWS_WITH(FindParameter(params, "Kt"), Contains("motor.Kt"));
}

TEST_CASE("assignments are checked whole before any is applied") {
  auto d = Hand();
  const auto params = ListParameters(*d);
  auto ctx = d->CreateDefaultContext();
  const System& motor1 = d->GetSubsystemByPath("hand.finger1.motor");
  const std::vector<ParameterAssignment> bad = {
      {"hand.finger1.motor.Kt", Matrix::Constant(1, 1, 0.2)},
      {"hand.finger2.motor.R", Matrix::Constant(1, 1, -5.0)}};
  CHECK_THROWS_WITH(ApplyParameters(params, bad, ctx.get()),
                    Contains("hand.finger2.motor.R") && Contains("[ohm]") &&
                        Contains("[0.001, 1000]") && Contains("-5"));
  CHECK(ctx->GetSubsystemContext(motor1).get_numeric_parameter_scalar(ParameterIndex{0}) ==
        0.05);  // untouched
  CHECK_THROWS_WITH(ApplyParameters(params, {{"setpoint.value", Matrix::Zero(2, 1)}}, ctx.get()),
                    Contains("expects a 1x1 value, got 2x1"));
  CHECK_THROWS_WITH(
      ApplyParameters(params, {{"hand.finger1.motor.Kt", Matrix::Constant(1, 1, NAN)}}, ctx.get()),
      Contains("not a number"));
  ApplyParameters(params, {{"hand.finger1.motor.Kt", Matrix::Constant(1, 1, 0.2)}}, ctx.get());
  CHECK(ctx->GetSubsystemContext(motor1).get_numeric_parameter_scalar(ParameterIndex{0}) == 0.2);
}

TEST_CASE("closest names rank by edit distance") {
  const std::vector<std::string> names = {"alpha", "beta", "gamma", "delta"};
  CHECK(ClosestNames("betta", names, 1) == std::vector<std::string>{"beta"});
  CHECK(ClosestNames("dalta", names, 2).front() == "delta");
}

TEST_CASE("a vector or matrix element out of range is named by its position") {
  ParameterSpec column = MakeParameterSpec("q0", Matrix::Zero(3, 1), "rad", -1.0, 1.0, "start");
  ParameterSpec square = MakeParameterSpec("K", Matrix::Zero(2, 2), "N/m", 0.0, 10.0, "gains");
  const ParameterInfo q0{"arm.q0", nullptr, ParameterIndex{0}, &column};
  const ParameterInfo k{"arm.K", nullptr, ParameterIndex{1}, &square};
  Matrix q(3, 1);
  q << 0.5, 0.2, 7.0;
  CHECK_THROWS_WITH(CheckParameterValue(q0, q), Contains("element 2 = 7 is out of range"));
  Matrix m(2, 2);
  m << 1, 2, -3, 4;  // row-major text [[1, 2], [-3, 4]]: the bad one is row 1, column 0
  CHECK_THROWS_WITH(CheckParameterValue(k, m), Contains("element (1, 0) = -3 is out of range"));
}

TEST_CASE("a very long name is shortened in messages, with its length") {
  const std::string name(100000, 'x');
  const std::string shown = ShortenForMessage(name);
  CHECK(shown.size() < 120);
  CHECK_THAT(shown, Contains("(100000 characters)"));
  CHECK(ShortenForMessage("plant.mass") == "plant.mass");
  auto d = Hand();
  const auto params = ListParameters(*d);
  try {
    FindParameter(params, name);
    FAIL("no error");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()).size() < 400);
  }
}

namespace {
// A motor whose torque constant comes from an input "Kt" instead of a parameter.
class DrivenMotor final : public LeafSystem {
 public:
  DrivenMotor() {
    DeclareVectorInputPort("Kt", 1);
    DeclareNumericParameter("R", 2.0, "ohm", 1e-3, 1e3, "winding resistance");
    DeclareVectorOutputPort("y", 1, [](const Context&, VectorView y) { y[0] = 0; });
  }
};

// experiment { Kt: Constant, Kt_from_gain: Gain, finger { motor: DrivenMotor, fed through the
// finger's exported input }, direct: DrivenMotor fed by the gain }.
std::unique_ptr<Diagram> DrivenHand() {
  DiagramBuilder finger_b;
  auto* motor = finger_b.AddNamedSystem<DrivenMotor>("motor");
  finger_b.ExportInput(motor->get_input_port("Kt"), "Kt");
  finger_b.ExportOutput(motor->get_output_port("y"), "y");
  DiagramBuilder b;
  auto* finger = b.AddSystem(finger_b.Build("finger"));
  auto* kt = b.AddNamedSystem<Constant>("Kt", 0.05, "N*m/A");
  auto* gain = b.AddNamedSystem<Gain>("scale", 2.0);
  auto* direct = b.AddNamedSystem<DrivenMotor>("direct");
  b.Connect(kt->get_output_port(), finger->get_input_port("Kt"));
  b.Connect(kt->get_output_port(), gain->get_input_port());
  b.Connect(gain->get_output_port(), direct->get_input_port("Kt"));
  return b.Build("experiment");
}
}  // namespace

TEST_CASE("a name a block reads from an input is refused naming the block that feeds it") {
  auto d = DrivenHand();
  const auto params = ListParameters(*d);
  // Through the finger's exported input to the constant, whose parameter has another name.
  CHECK_THROWS_WITH(FindParameter(params, "finger.motor.Kt"),
                    Contains("'finger.motor.Kt' is not a parameter: finger.motor takes Kt from its "
                             "input 'Kt', fed by output 'y' of Kt; set Kt.value instead"));
  CHECK_THROWS_WITH(FindParameter(params, "direct.Kt"),
                    Contains("fed by output 'y' of scale; set scale.K instead"));
  // A name that is no input either keeps the closest-names message.
  CHECK_THROWS_WITH(FindParameter(params, "finger.motor.Rx"), Contains("closest: finger.motor.R"));
  auto context = d->CreateDefaultContext();
  CHECK_THROWS_WITH(
      ApplyParameters(params, {{"finger.motor.Kt", Matrix::Constant(1, 1, 0.1)}}, context.get()),
      Contains("set Kt.value instead"));
}
