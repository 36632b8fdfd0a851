// Looks up the scenarios embedded from scenarios/ (see builtin_scenarios.hpp).
#include "app/builtin_scenarios.hpp"

#include <cassert>

namespace ef::app {

std::string_view builtin_scenario(std::string_view name) {
  for (const BuiltinScenario* s = kBuiltinScenarios; !s->name.empty(); ++s)
    if (s->name == name) return s->text;
  assert(false && "not a built-in scenario");
  return {};
}

}  // namespace ef::app
