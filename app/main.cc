// glio: the GLIO-sim command line. Each subcommand lives in its own cmd_<name>.cc and registers
// itself here; exit codes: 0 ok, 1 a run failed its own checks, 2 bad input.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/cli_common.h"
#include "common/input_error.h"
#include "harness/scenario_loader.h"

int main(int argc, char** argv) {
  CLI::App app{
      "glio: GNSS/LiDAR/IMU odometry (GLIO, Sun et al. 2024) with a simulated orchard in the "
      "loop.\nRun 'glio <command> --help' for one command's options.",
      "glio"};
  app.set_version_flag("--version", std::string("glio ") + GLIO_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  app::RegisterRun(app);
  app::RegisterSweep(app);
  app::RegisterEval(app);
  app::RegisterRecord(app);
  app::RegisterReplay(app);
  app::RegisterWorld(app);
  app::RegisterRender(app);
  app::RegisterScore(app);
  app::RegisterCompare(app);
  app::RegisterRealism(app);

  // Subcommands run inside parse() (their callbacks) and report failure by throwing.
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: glio: " << glio::OneLine(e.what()) << " (see 'glio --help')\n";
    return 2;
  } catch (const glio::InputError& e) {
    // The one error of the project's code: bad input (exit 2) or a run that failed its checks or
    // its I/O (exit 1); an empty message when the command already said why.
    if (*e.what() != '\0') std::cerr << "error: " << glio::OneLine(e.what()) << '\n';
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "error: " << glio::OneLine(e.what()) << '\n';
    return 1;
  }
  return 0;
}
