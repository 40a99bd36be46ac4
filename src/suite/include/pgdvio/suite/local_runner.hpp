#pragma once
// Runs a plan on this machine with N parallel jobs: first the sequences still missing from the
// cache, then every run without a matching result.json (finished runs are kept and skipped,
// so an interrupted bench resumes where it stopped).
#include <cstddef>

#include "pgdvio/suite/plan.hpp"

namespace pgdvio::suite {

struct LocalRunCounts {
  std::size_t runs = 0;     ///< runs in the plan
  std::size_t skipped = 0;  ///< finished before, kept
  std::size_t done = 0;     ///< run now
  std::size_t failed = 0;   ///< run now and failed (or could not be made)
};

/// `jobs` >= 1 processes at a time. `tty`: draw the progress bar in place (else log lines).
LocalRunCounts run_local(const Plan& plan, int jobs, bool tty);

}  // namespace pgdvio::suite
