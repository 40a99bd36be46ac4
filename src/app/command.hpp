#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and registers itself through a factory that
// main.cpp lists. A command's run() returns the exit code; bad input is thrown as InputError.
#include <CLI/CLI.hpp>
#include <functional>

namespace pgdvio::app {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

}  // namespace pgdvio::app
