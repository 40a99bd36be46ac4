#include "pgdvio/suite/bench_outputs.hpp"

#include <unistd.h>

#include <fstream>

#include "pgdvio/suite/ate_plot.hpp"
#include "pgdvio/suite/tables.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;

void write_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp) << text;
  fs::rename(tmp, file);
}

}  // namespace

Results write_bench_outputs(const Plan& plan) {
  const Results r = collect_results(plan);
  const fs::path out(plan.out);
  write_atomically(out / "results.json", results_json(r).dump(1) + "\n");
  write_atomically(out / "tables.md", tables_markdown(r));
  plot_ate(r, out / "ate.png");
  plot_ate(r, out / "ate.svg");
  return r;
}

}  // namespace pgdvio::suite
