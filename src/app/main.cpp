// eventfleet: one program, one subcommand per job. Exit status: 0 success, 2 invalid input or usage,
// 1 internal failure (cli.md).
#include <cstdio>
#include <exception>
#include <iostream>

#include "app/commands.hpp"
#include "bridge/bridge_error.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App root{"eventfleet: optimal event handling by a fleet of UAVs (de Roo, Frasca, Carloni)"};
  root.require_subcommand(1);
  root.set_version_flag("--version", "eventfleet 0.1.0");
  int exit_code = 0;
  ef::app::add_coverage_command(root, exit_code);
  ef::app::add_plan_command(root, exit_code);
  ef::app::add_track_command(root, exit_code);
  ef::app::add_run_command(root, exit_code);
  ef::app::add_check_command(root, exit_code);
  ef::app::add_serve_command(root, exit_code);
  ef::app::add_sweep_command(root, exit_code);
  ef::app::add_fleet_commands(root, exit_code);
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);  // prints the usage error
    return 2;
  } catch (const ef::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const ef::bridge::BridgeError& e) {
    std::cerr << "error: " << e.what() << "\n";  // a peer process or the middleware failed
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
