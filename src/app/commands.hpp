// The subcommands of `eventfleet` (../shared/spec/cli.md). Each lives in its own file and registers
// itself on the root CLI11 app; its callback stores the exit code in `exit_code`.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>

#include "commands/out_dir.hpp"

namespace ef::app {

void add_coverage_command(CLI::App& root, int& exit_code);
void add_plan_command(CLI::App& root, int& exit_code);
void add_track_command(CLI::App& root, int& exit_code);
void add_run_command(CLI::App& root, int& exit_code);
void add_check_command(CLI::App& root, int& exit_code);
void add_serve_command(CLI::App& root, int& exit_code);
void add_sweep_command(CLI::App& root, int& exit_code);
void add_fleet_commands(CLI::App& root, int& exit_code);  // fleet, ground, uav (fleet.cpp)

using commands::prepare_out_dir;  // commands/out_dir.hpp

}  // namespace ef::app
