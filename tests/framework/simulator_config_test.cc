// SimulatorConfig's one field list: every field is listed once, set from text with its range
// checked, and written back as text that reads to the same value.
#include <catch2/catch.hpp>

#include "framework/simulator_config.h"
#include "framework/types.h"

namespace handsim {

TEST_CASE("the field list names every SimulatorConfig field once, and its text round-trips") {
  SimulatorConfig config;
  const auto& fields = SimulatorConfigFields();
  REQUIRE(fields.size() == 6);
  // Set each field to a value other than its default through its text, then read it back.
  FindSimulatorConfigField("integrator").Set(&config, "rk4");
  FindSimulatorConfigField("rtol").Set(&config, "1e-7");
  FindSimulatorConfigField("atol").Set(&config, "2.5e-10");
  FindSimulatorConfigField("max_step").Set(&config, "0.01");
  FindSimulatorConfigField("fixed_step").Set(&config, "5e-4");
  FindSimulatorConfigField("max_steps").Set(&config, "12345");
  CHECK(config.integrator == "rk4");
  CHECK(config.rtol == 1e-7);
  CHECK(config.atol == 2.5e-10);
  CHECK(config.max_step == 0.01);
  CHECK(config.fixed_step == 5e-4);
  CHECK(config.max_steps == 12345);
  SimulatorConfig copy;
  for (const SimulatorConfigField& f : fields) f.Set(&copy, f.Text(config));
  CHECK(copy.integrator == config.integrator);
  CHECK(copy.rtol == config.rtol);
  CHECK(copy.atol == config.atol);
  CHECK(copy.max_step == config.max_step);
  CHECK(copy.fixed_step == config.fixed_step);
  CHECK(copy.max_steps == config.max_steps);
  CHECK(FindSimulatorConfigField("rtol").Text(config) == "1e-07");
  CHECK_NOTHROW(ValidateSimulatorConfig(config));
}

TEST_CASE("a simulator setting out of its range is refused with the key, the text and the range") {
  SimulatorConfig config;
  const SimulatorConfigField& rtol = FindSimulatorConfigField("rtol");
  CHECK_THROWS_WITH(rtol.Set(&config, "-1"), "rtol must be a number > 0, not '-1'");
  CHECK_THROWS_WITH(rtol.Set(&config, "0"), Catch::Contains("a number > 0"));
  CHECK_THROWS_WITH(rtol.Set(&config, "1e-6x"), Catch::Contains("not '1e-6x'"));
  CHECK_THROWS_WITH(rtol.Set(&config, "inf"), Catch::Contains("not 'inf'"));
  // 0 means "no limit" for the step limits only.
  CHECK_NOTHROW(FindSimulatorConfigField("max_step").Set(&config, "0"));
  CHECK_THROWS_WITH(FindSimulatorConfigField("fixed_step").Set(&config, "0"),
                    "fixed_step must be a number > 0 [s], not '0'");
  CHECK_THROWS_WITH(FindSimulatorConfigField("max_steps").Set(&config, "2.5"),
                    Catch::Contains("a whole number > 0"));
  CHECK_THROWS_WITH(FindSimulatorConfigField("integrator").Set(&config, "rk5"),
                    Catch::Contains("one of cvode-bdf"));
  CHECK_THROWS_WITH(FindSimulatorConfigField("rtl"), Catch::Contains("known: integrator, rtol"));
  CHECK(config.rtol == SimulatorConfig{}.rtol);  // nothing was set by a refused text
  config.atol = -1;
  CHECK_THROWS_WITH(ValidateSimulatorConfig(config), Catch::Contains("atol"));
}

}  // namespace handsim
