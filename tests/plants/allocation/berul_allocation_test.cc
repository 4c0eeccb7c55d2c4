// No heap allocation in a closed BERUL loop (plant, object, ISMC and posture controllers) once it
// runs, counted with a replaced global operator new: its own executable, and not under the
// sanitizers, whose allocator the replacement would fight.
#include <catch2/catch.hpp>

#include "../../allocation_counter.h"
#include "blocks/compliance/ismc_task_controller.h"
#include "blocks/compliance/posture_controller.h"
#include "blocks/compliance/task_space_model_evaluator.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/berul/berul_finger.h"
#include "plants/berul/berul_thumb.h"
#include "plants/berul/grasped_object.h"
#include "plants/berul/task_space_models.h"

using handsim_test::g_allocations;

using namespace handsim;

namespace {

// A BERUL finger or thumb on the rubber ball under its ISMC and posture controllers (as the
// paper-003 loops, without sensor and tuner): every BERUL callback on the hot path. With
// shared_model, both controllers read one TaskSpaceModelEvaluator, as in diagrams/.
template <class Plant, class Params, class Model>
std::unique_ptr<Diagram> GraspLoop(Params p, IsmcSettings ismc_settings,
                                   PostureSettings posture_settings, bool shared_model) {
  p.contact_force_input = true;
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<Plant>("plant", p);
  auto model = std::make_shared<Model>(p);
  const int n = model->num_dofs();
  const double r0 = plant->get_output_port("r").Eval(*plant->CreateDefaultContext())[0];
  GraspedObjectParameters ball = RubberBallParameters();
  ball.radius = r0 - ball.pad_radius - 0.002;  // touched after 2 mm
  auto* object = b.AddNamedSystem<GraspedObject>("object", ball);
  auto* demand = b.AddNamedSystem<Constant>("r_d", r0 - 0.005, "m");
  ismc_settings.model_terms_input = shared_model;
  posture_settings.model_terms_input = shared_model;
  auto* ismc = b.AddNamedSystem<IsmcTaskController>("ismc", model, ismc_settings);
  auto* posture = b.AddNamedSystem<PostureController>("posture", model, posture_settings);
  if (shared_model) {
    auto* terms = b.AddNamedSystem<TaskSpaceModelEvaluator>("model", model);
    b.Connect(*plant, "q", *terms, "q");
    b.Connect(*plant, "qd", *terms, "qd");
    b.Connect(*terms, "terms", *ismc, "model_terms");
    b.Connect(*terms, "terms", *posture, "model_terms");
  }
  auto* sum = b.AddNamedSystem<Sum>("sum", "++", n);
  b.Connect(*plant, "r", *object, "r");
  b.Connect(*plant, "r_dot", *object, "r_dot");
  b.Connect(*object, "force", *plant, "contact_force");
  b.Connect(*object, "force", *ismc, "f_s");
  b.Connect(*plant, "q", *ismc, "q");
  b.Connect(*plant, "qd", *ismc, "qd");
  b.Connect(*demand, "y", *ismc, "r_d");
  b.Connect(*plant, "q", *posture, "q");
  b.Connect(*plant, "qd", *posture, "qd");
  b.Connect(ismc->get_output_port("torque"), sum->get_input_port(0));
  b.Connect(posture->get_output_port("torque"), sum->get_input_port(1));
  b.Connect(sum->get_output_port(0), plant->get_input_port("torque"));
  return b.Build("grasp");
}

long AllocationsWhileRunning(const Diagram& diagram) {
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 1e-3;
  Simulator sim(diagram, nullptr, config);
  sim.AdvanceTo(0.01);
  const long before = g_allocations.load();
  sim.AdvanceTo(0.3);
  CHECK(sim.statistics().discrete_updates >= 290);
  return g_allocations.load() - before;
}

}  // namespace

TEST_CASE("a BERUL grasp loop allocates no heap memory once it runs") {
  for (const bool shared_model : {false, true}) {
    INFO("shared model evaluation " << shared_model);
    const auto index = GraspLoop<BerulFinger, BerulFingerParameters, FingerTaskSpaceModel>(
        IndexFingerParameters(), IndexFingerIsmcSettings(), IndexFingerPostureSettings(),
        shared_model);
    CHECK(AllocationsWhileRunning(*index) == 0);
    const auto thumb = GraspLoop<BerulThumb, BerulThumbParameters, ThumbTaskSpaceModel>(
        ThumbParameters(), ThumbIsmcSettings(), ThumbPostureSettings(), shared_model);
    CHECK(AllocationsWhileRunning(*thumb) == 0);
  }
  // The ring finger has one dof: ISMC alone (the posture controller needs a null space).
  BerulFingerParameters ring = RingFingerParameters();
  ring.contact_force_input = true;
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<BerulFinger>("plant", ring);
  auto model = std::make_shared<FingerTaskSpaceModel>(ring);
  const double r0 = plant->get_output_port("r").Eval(*plant->CreateDefaultContext())[0];
  auto* object = b.AddNamedSystem<GraspedObject>("object", BalloonParameters());
  auto* demand = b.AddNamedSystem<Constant>("r_d", r0 - 0.005, "m");
  auto* ismc = b.AddNamedSystem<IsmcTaskController>("ismc", model, RingFingerIsmcSettings());
  b.Connect(*plant, "r", *object, "r");
  b.Connect(*plant, "r_dot", *object, "r_dot");
  b.Connect(*object, "force", *plant, "contact_force");
  b.Connect(*object, "force", *ismc, "f_s");
  b.Connect(*plant, "q", *ismc, "q");
  b.Connect(*plant, "qd", *ismc, "qd");
  b.Connect(*demand, "y", *ismc, "r_d");
  b.Connect(*ismc, "torque", *plant, "torque");
  const auto ring_loop = b.Build("ring");
  CHECK(AllocationsWhileRunning(*ring_loop) == 0);
}
