// The `pgdvio` command line: parses, dispatches to one subcommand, and turns bad input into a
// one-line message with exit code 2. No algorithms live here.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "pgdvio/core/error.hpp"

namespace pgdvio::app {
Command make_version_command(CLI::App& parent);
Command make_eval_command(CLI::App& parent);
Command make_eval_map_command(CLI::App& parent);
Command make_info_command(CLI::App& parent);
Command make_simulate_command(CLI::App& parent);
Command make_run_command(CLI::App& parent);
Command make_simulate_imu_command(CLI::App& parent);
Command make_config_command(CLI::App& parent);
Command make_report_command(CLI::App& parent);
Command make_bench_command(CLI::App& parent);
}  // namespace pgdvio::app

namespace {

/// CLI11 checks required options before unexpected ones, so `pgdvio eval --bgo` would complain
/// about a missing --gt instead of naming the typo. This finds the first unknown option first.
std::optional<std::string> first_unknown_option(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  CLI::App* sub = nullptr;
  for (CLI::App* s : app.get_subcommands([](CLI::App*) { return true; }))
    if (s->get_name() == argv[1]) sub = s;
  if (sub == nullptr) return std::nullopt;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    char* end = nullptr;
    std::strtod(arg.c_str(), &end);
    if (end != nullptr && *end == '\0') continue;  // a negative number is a value
    const std::string name = arg.substr(0, arg.find('='));
    if (sub->get_option_no_throw(name) == nullptr) return name;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pgdvio::app;
  CLI::App app{"pgdvio: plane-aided RGB-D + IMU odometry (PGD-VIO)"};
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  std::vector<Command> commands;
  commands.push_back(make_version_command(app));
  commands.push_back(make_run_command(app));
  commands.push_back(make_eval_command(app));
  commands.push_back(make_eval_map_command(app));
  commands.push_back(make_info_command(app));
  commands.push_back(make_simulate_command(app));
  commands.push_back(make_simulate_imu_command(app));
  commands.push_back(make_config_command(app));
  commands.push_back(make_report_command(app));
  commands.push_back(make_bench_command(app));

  if (const auto unknown = first_unknown_option(app, argc, argv)) {
    std::cerr << "pgdvio " << argv[1] << ": error: unknown option " << *unknown << " (see pgdvio "
              << argv[1] << " --help)\n";
    return 2;
  }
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
