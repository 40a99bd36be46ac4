// The `pgdvio` command line: parses, dispatches to one subcommand, and turns bad input into a
// one-line message with exit code 2. No algorithms live here.
#include <exception>
#include <iostream>
#include <vector>

#include "command.hpp"
#include "pgdvio/core/error.hpp"

namespace pgdvio::app {
Command make_version_command(CLI::App& parent);
Command make_eval_command(CLI::App& parent);
Command make_info_command(CLI::App& parent);
Command make_simulate_command(CLI::App& parent);
Command make_run_command(CLI::App& parent);
Command make_simulate_imu_command(CLI::App& parent);
}  // namespace pgdvio::app

int main(int argc, char** argv) {
  using namespace pgdvio::app;
  CLI::App app{"pgdvio: plane-aided RGB-D + IMU odometry (PGD-VIO)"};
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  std::vector<Command> commands;
  commands.push_back(make_version_command(app));
  commands.push_back(make_run_command(app));
  commands.push_back(make_eval_command(app));
  commands.push_back(make_info_command(app));
  commands.push_back(make_simulate_command(app));
  commands.push_back(make_simulate_imu_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (what.empty()) what = "invalid command line (see pgdvio --help)";
    std::cerr << "pgdvio: error: " << what << "\n";
    return 2;
  }
  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const pgdvio::InputError& e) {
      std::cerr << "pgdvio " << c.app->get_name() << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "pgdvio " << c.app->get_name() << ": internal error: " << e.what() << "\n";
      return 1;
    }
  }
  return 2;
}
