#pragma once
// Progress and log sinks are passed in (no globals). Both may be empty.
#include <functional>
#include <string_view>

namespace ll {

// stage: a short name ("brain extraction"); fraction in [0, 1].
using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

enum class LogLevel { Debug, Info, Warn, Error };
using LogFn = std::function<void(LogLevel, std::string_view message)>;

struct Sinks {
  ProgressFn progress;
  LogFn log;
  void report(std::string_view stage, double f) const { if (progress) progress(stage, f); }
  void info(std::string_view m) const { if (log) log(LogLevel::Info, m); }
  void warn(std::string_view m) const { if (log) log(LogLevel::Warn, m); }
};

}  // namespace ll
