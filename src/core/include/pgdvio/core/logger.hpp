#pragma once
// The estimator and the other libraries never print; they report through an injected Logger.
#include <string>

namespace pgdvio {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

class Logger {
 public:
  virtual ~Logger() = default;
  virtual void log(LogLevel level, const std::string& message) = 0;
};

/// A logger that drops everything (the default when none is injected).
class NullLogger final : public Logger {
 public:
  void log(LogLevel, const std::string&) override {}
};

}  // namespace pgdvio
