// stickslip: the command-line tool. main only dispatches to the registered subcommands
// (cmd_*.cpp). Bad input (stickslip::InputError, CLI11 parse errors) exits with status 2 and a
// one-line message on stderr; nothing is written in that case.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "stickslip/version.hpp"

int main(int argc, char** argv) {
  stickslip::cli::set_argv(argc, argv);
  CLI::App app{"stickslip: stability and bifurcation analysis of a mass on a moving belt with LuGre "
               "friction and the Stribeck effect (see docs/)."};
  app.set_version_flag("--version", std::string("stickslip ") + stickslip::version);
  app.require_subcommand(1);
  for (auto setup : stickslip::cli::registered_commands()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "stickslip: error: " << e.what() << "\n";
    return 2;
  } catch (const stickslip::InputError& e) {
    std::cerr << "stickslip: error: " << stickslip::cli::with_config_origin(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickslip: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
