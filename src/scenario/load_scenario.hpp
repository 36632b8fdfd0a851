// Reading and validating scenario files, version 1 (../shared/spec/scenario.md), into the value type of
// core/scenario.hpp. The only YAML reader of the project: yaml-cpp stays private to this library.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "core/scenario.hpp"

namespace ef {

// Reads and validates a scenario file. Throws InputError ("file:line:col: key.path: reason").
Scenario load_scenario(const std::filesystem::path& file);
// The same from text; `display_name` is used in messages and `base_dir` resolves `domain.map`.
Scenario parse_scenario(std::string_view text, const std::string& display_name,
                        const std::filesystem::path& base_dir);

}  // namespace ef
