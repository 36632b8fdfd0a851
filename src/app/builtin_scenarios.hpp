// The scenarios built into `eventfleet` (what `coverage` and `run` use without a scenario file): the text
// of scenarios/<name>.yaml, embedded at build time by src/app/embed_scenarios.cmake, so that editing the
// file rebuilds the binary and the two can never differ.
#pragma once

#include <string_view>

namespace ef::app {

struct BuiltinScenario {
  std::string_view name;  // the file's name under scenarios/, without .yaml
  std::string_view text;  // the file's bytes
};

// Generated (builtin_scenarios_data.cpp in the build tree); the last entry has an empty name.
extern const BuiltinScenario kBuiltinScenarios[];

// The text of the built-in scenario `name` ("paper-fig3", "paper-fig8"); asserts that it is built in.
std::string_view builtin_scenario(std::string_view name);

}  // namespace ef::app
