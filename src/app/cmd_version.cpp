#include <iostream>

#include "command.hpp"

namespace pgdvio::app {

Command make_version_command(CLI::App& parent) {
  Command c;
  c.app = parent.add_subcommand("version", "Print the pgdvio version");
  c.run = [] {
    std::cout << "pgdvio " << PGDVIO_VERSION << "\n";
    return 0;
  };
  return c;
}

}  // namespace pgdvio::app
