#pragma once
// Range and consistency checks of the estimator's options. The estimator asserts on these (inside
// the library they are programmer errors); options that come from a user (a config file, the
// streaming API, Python) are bad input and go through this check first (docs/robustness.md).
#include <functional>
#include <string>

namespace pgdvio {

struct EstimatorOptions;

/// Called with the option's path below `estimator.` (e.g. "tracker.klt_window") and the reason;
/// must not return (it throws).
using OptionComplaint = std::function<void(const std::string& path, const std::string& reason)>;

/// Checks every option: every number finite, counts and sizes positive, probabilities inside
/// (0, 1), σ positive, a known mode and matcher, no minimum above its maximum. On the first bad
/// one it calls `fail`; without one it throws InputError("estimator.PATH: reason").
void check_estimator_options(const EstimatorOptions& options, const OptionComplaint& fail = {});

}  // namespace pgdvio
