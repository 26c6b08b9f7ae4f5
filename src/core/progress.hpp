#pragma once
// Progress and log sinks are passed in (no globals). Both may be empty. The CLI fills them from
// a ProgressReporter (core/progress_reporter.hpp: bar, plain lines or JSON on stderr).
#include <functional>
#include <string>
#include <string_view>

namespace ll {

// stage: a short name ("brain extraction"); fraction in [0, 1] of that stage. May be called
// from several threads at once (the reporter keeps the largest fraction seen per stage).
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

// One stage of a job and its share of the job's time (any positive unit: the weights are
// normalised). A library that runs several stages says what they are and how long each takes
// relative to the others (e.g. mri::pipelineStages), so a reporter can give one percent and one
// ETA for the whole job.
struct ProgressStage {
  std::string name;
  double weight = 1.0;
};

}  // namespace ll
