// The study inverse_stiffness_limit (paper 000, issue 19): registered for paper 000, the local and
// global residuals of steps 2 and 3 agree, and its table of what the hand can realise obeys what
// a box of joint stiffnesses must: a wider box (the same k_min, a larger k_max) contains the
// narrower one, so no maximum falls as k_max / k_min grows; holding the rotational stiffnesses
// can only lower the largest K_x / K_y; and no box puts the compliance centre at the 40 mm tip.
#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "diagrams/registry.h"

using namespace handsim;

TEST_CASE(
    "inverse_stiffness_limit: the local solver is at the global optimum, the limits grow with the "
    "box") {
  const StudyEntry* found = nullptr;
  for (const StudyEntry& s : BuiltinDiagrams().studies())
    if (s.name == "inverse_stiffness_limit") found = &s;
  REQUIRE(found != nullptr);
  const StudyEntry& study = *found;
  CHECK(study.paper == "000");
  std::map<std::string, double> value;
  for (const KeyFigure& k : study.run()) value[k.name] = k.value;
  REQUIRE(value.size() == 10 + 3 + 3 * 5);
  for (const std::string step : {"step 2: ", "step 3: "}) {
    INFO(step);
    const double local = value.at(step + "distance, local solver");
    for (const std::string global :
         {"distance, global (MLSL multistart)", "distance, global (DIRECT-L)"})
      CHECK(value.at(step + global) == Approx(local).epsilon(1e-6));
  }
  CHECK(value.at("step 2: K_x / K_y, local solver") ==
        Approx(value.at("step 2: K_x / K_y, global optimum of the distance")).epsilon(1e-4));
  // Weighting the other axes down buys contrast.
  CHECK(value.at("step 2 with weights (1, 1, w, w, w, w), w = 0.1: K_x / K_y, local solver") >
        2 * value.at("step 2: K_x / K_y, local solver"));
  const double step3_centre = value.at("step 3: compliance-centre height, local solver");
  double last_ratio = 0, last_centre = 0;
  for (const std::string bounds : {"10 (k_max 0.5", "100 (k_max 5", "1000 (k_max 50",
                                   "10000 (k_max 500", "1e+05 (k_max 5000"}) {
    INFO(bounds);
    const std::string b = "k_max / k_min = " + bounds + " N*m/rad): ";
    const double ratio = value.at(b + "largest K_x / K_y");
    const double held = value.at(b + "largest K_x / K_y with K_rx, K_ry >= k_rot_high");
    const double centre = value.at(b + "highest compliance centre");
    CHECK(ratio >= last_ratio * (1 - 1e-9));
    CHECK(centre >= last_centre * (1 - 1e-9));
    CHECK(held <= ratio * (1 + 1e-9));
    CHECK(centre < 0.04);
    last_ratio = ratio;
    last_centre = centre;
  }
  // The strategy's own box (1000) holds the inverse model's answers.
  CHECK(value.at("k_max / k_min = 1000 (k_max 50 N*m/rad): highest compliance centre") >=
        step3_centre);
  CHECK(value.at("k_max / k_min = 1000 (k_max 50 N*m/rad): largest K_x / K_y") >=
        value.at("step 2: K_x / K_y, local solver"));
}
