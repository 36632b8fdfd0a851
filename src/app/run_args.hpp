// What `run` shares with `fleet` and `ground` (cli.md: "Same options as run, the same --json document"):
// the options, and the mission flown and printed, with its Individual Systems here or behind a fleet link.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "commands/run_mission.hpp"

namespace ef::app {

struct RunArgs {
  std::string scenario;
  bool json = false;
  std::string out;
  std::string policy = "paper";
  std::string queue = "wait";
  std::optional<double> duration;
  bool quiet = false;
  std::string mcap;  // --mcap FILE (docs/mcap.md)
  std::string mcap_compression = "zstd";
  int threads = 0;  // --threads: the flight stacks' (0: every hardware thread)
};

// --json, --out, --policy, --queue, --duration, --quiet, --mcap, --mcap-compression, --threads.
void add_run_options(CLI::App* sub, RunArgs& args);
// Flies the mission (`fleet`: null for the in-process fleet) and prints it as `run` does.
void run_and_print(const RunArgs& args, const commands::FleetFactory& fleet);

}  // namespace ef::app
