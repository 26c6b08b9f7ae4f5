#pragma once
// ProgressReporter: turns the stage/fraction reports of a job (ll::Sinks::progress, from any
// thread) and its log lines into what a person or a tool reads on stderr (docs/progress.md):
//
//   Bar    one line redrawn in place with '\r' (stage, percent, bar, elapsed, ETA), at most
//          every redrawSeconds; a stage that reaches 100 % ends its line (the next stage starts
//          a new one); log lines are printed above it; finish() ends the last line.
//   Plain  "PREFIX: stage: 40% (0:12, ETA 0:18)" when a stage starts and at every
//          plainStepPercent of it (CI logs, pipes).
//   Json   one JSON object a line: {"stage":..,"stage_fraction":..,"fraction":..,"elapsed_s":..,
//          "eta_s":..} (eta_s null while unknown), log lines as {"level":..,"message":..}, and a
//          last {"stage":"done",..} (or "aborted" when the job threw).
//   None   no progress; log lines as in Plain.
//
// The job: with a plan (setPlan: weighted stages) the job fraction is
//   (sum of the weights of the plan's stages before this one + weight * stage fraction) / total
// and never goes down; stages outside the plan are shown by name but do not move it. Without a
// plan every stage is its own job. ETA = elapsed * (1 - F) / F, with F and the elapsed time of
// the job (plan) or of the stage (no plan); unknown below 0.5 %. A stage's clock starts at its
// first report if that is 0, else at the report before it (or the job's start).
//
// Percent never goes down within a stage (reports from worker threads may arrive out of
// order: the largest fraction seen counts); a stage that finished and starts again after
// another stage is a new run of it.
//
// Thread-safe: one mutex around the state and the writes. The clock and the writer can be
// replaced (tests use a fake clock and a string).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/progress.hpp"

namespace ll {

enum class ProgressStyle { None, Bar, Plain, Json };

// --progress: auto is Bar when stderr is a terminal, Plain otherwise (progress_terminal.hpp).
enum class ProgressMode { Auto, Bar, Plain, Json, None };
struct ProgressModeName {
  const char* name;
  ProgressMode mode;
};
inline constexpr ProgressModeName kProgressModeNames[] = {{"auto", ProgressMode::Auto},
                                                          {"bar", ProgressMode::Bar},
                                                          {"plain", ProgressMode::Plain},
                                                          {"json", ProgressMode::Json},
                                                          {"none", ProgressMode::None}};
std::optional<ProgressMode> parseProgressMode(std::string_view name);

struct ProgressOptions {
  ProgressStyle style = ProgressStyle::Plain;
  std::string prefix;                  // "layerlens mri": starts plain progress and log lines
  int columns = 80;                    // Bar: the line stays below this width
  double redrawSeconds = 0.1;          // Bar and Json: at most one line per this (stage changes excepted)
  int plainStepPercent = 10;           // Plain: a line at every this many percent of a stage
  LogLevel minLogLevel = LogLevel::Info;
  double tickSeconds = 0;              // Bar: redraw this often without reports (elapsed keeps
                                       // running); 0: only on reports. Starts a thread.
  std::function<double()> clock;       // seconds; default: steady_clock
  std::function<void(std::string_view)> write;  // default: stderr, flushed
};

// "m:ss" below an hour, "h:mm:ss" above; "--:--" for a negative (unknown) time.
std::string formatClock(double seconds);
// The Bar line (no '\r'): "stage  42% [#####-----] 0:35 ETA 1:20", shorter than `columns`
// (the stage name is cut to fit). eta < 0: unknown.
std::string formatBarLine(std::string_view stage, double fraction, double elapsed, double eta, int columns);
// ETA from the elapsed time and the fraction done; -1 when unknown (fraction below 0.5 %).
double etaSeconds(double elapsed, double fraction);

class ProgressReporter {
 public:
  explicit ProgressReporter(ProgressOptions options = {});
  // finish(): "done", or "aborted" when destroyed while an exception unwinds.
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // The job's weighted stages (empty: every stage is its own job).
  void setPlan(std::vector<ProgressStage> plan);
  void report(std::string_view stage, double fraction);
  void log(LogLevel level, std::string_view message);
  // Ends the output (the bar's newline, Json's last line); later reports are ignored.
  void finish(bool ok = true);
  // progress and log bound to this reporter (they keep its state alive, so copies may outlive it).
  Sinks sinks() const;
  ProgressStyle style() const;

  struct Snapshot {
    std::string stage;
    double stageFraction = 0, fraction = 0, elapsed = 0, eta = -1;
  };
  Snapshot snapshot() const;

 private:
  struct State;
  static void reportTo(State& s, std::string_view stage, double fraction);
  static void logTo(State& s, LogLevel level, std::string_view message);
  static void finishOn(State& s, bool ok);
  std::shared_ptr<State> state_;
  int uncaught_ = 0;
};

}  // namespace ll
