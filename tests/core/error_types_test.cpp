// Each library throws its own error type for bad input, and every one of them is an InputError (the
// command line's exit code 2).
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "scenario/load_scenario.hpp"
#include "vehicle/quadcopter_params.hpp"

using namespace ef;

TEST(ErrorTypes, ScenarioFilesThrowScenarioError) {
  EXPECT_THROW(parse_scenario("version: 1\nnope: 3\n", "x.yaml", "."), ScenarioError);
  EXPECT_THROW(parse_scenario("version: [\n", "x.yaml", "."), ScenarioError);
  EXPECT_THROW(load_scenario("/nonexistent/file.yaml"), ScenarioError);
}

TEST(ErrorTypes, UnknownModelsThrowModelError) {
  EXPECT_THROW(vehicle::model_by_name("no-such-model", RotorLayout::x), ModelError);
}

TEST(ErrorTypes, EveryLibraryErrorIsAnInputError) {
  static_assert(std::is_base_of_v<InputError, ScenarioError>);
  static_assert(std::is_base_of_v<InputError, PlanningError>);
  static_assert(std::is_base_of_v<InputError, ModelError>);
  static_assert(std::is_base_of_v<InputError, MissionError>);
  try {
    parse_scenario("version: 2\n", "v.yaml", ".");
    FAIL() << "version 2 must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("v.yaml"), std::string::npos) << e.what();
  }
}
