#pragma once
// The estimator options' checks (pgdvio/estimator/options_check.hpp) for options a config file
// set: the error names the file and the key's line, InputError "FILE:LINE: estimator.key:
// reason", exit code 2 (docs/robustness.md).
#include <string>

#include "pgdvio/io/config.hpp"

namespace pgdvio {
struct EstimatorOptions;
}

namespace pgdvio::app {

/// Throws InputError for an option outside its range or contradicting another (the library's
/// check_estimator_options), with the line of its key in `config`'s file where it was written.
void check_estimator_options(const EstimatorOptions& opts, const Config& config);

}  // namespace pgdvio::app
