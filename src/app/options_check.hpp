#pragma once
// Range and consistency checks of the estimator's options as a config file sets them. The
// library asserts on these (they are programmer errors inside it); from a file they are bad
// input: InputError "FILE:LINE: estimator.key: reason", exit code 2 (docs/robustness.md).
#include <string>

#include "pgdvio/io/config.hpp"

namespace pgdvio {
struct EstimatorOptions;
}

namespace pgdvio::app {

/// Throws InputError for an option outside its range (every number must be finite, counts and
/// sizes positive, probabilities inside (0, 1), σ positive), an unknown mode or matcher, or
/// options that contradict each other (a minimum above its maximum).
void check_estimator_options(const EstimatorOptions& opts, const Config& config);

}  // namespace pgdvio::app
