#include "core/progress_reporter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

namespace ll {

std::optional<ProgressMode> parseProgressMode(std::string_view name) {
  for (const auto& n : kProgressModeNames)
    if (name == n.name) return n.mode;
  return std::nullopt;
}

std::string formatClock(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long t = long(s);  // whole seconds (the clock of a bar does not round up)
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

double etaSeconds(double elapsed, double f) {
  if (f >= 1.0) return 0.0;
  if (!(f >= 0.005) || !(elapsed >= 0)) return -1.0;
  return elapsed * (1.0 - f) / f;
}

namespace {
int percentOf(double f) { return std::clamp(int(std::floor(f * 100.0 + 1e-9)), 0, 100); }
}  // namespace

std::string formatBarLine(std::string_view stage, double fraction, double elapsed, double eta, int columns) {
  const int width = std::max(columns, 20) - 1;  // the last column would wrap on some terminals
  char num[8];
  std::snprintf(num, sizeof num, "%3d%%", percentOf(fraction));
  const std::string tail = "] " + formatClock(elapsed) + " ETA " + formatClock(eta);
  // stage, space, percent, " [", bar, tail: the bar gets 10..40 columns, the stage what is left.
  const int fixed = 1 + 4 + 2 + int(tail.size());
  int label = std::min<int>(int(stage.size()), std::max(0, width - fixed - 10));
  label = std::min(label, 32);
  const int bar = std::clamp(width - fixed - label, 1, 40);
  std::string name(stage.substr(0, std::size_t(label)));
  if (int(stage.size()) > label && label >= 4) name.replace(std::size_t(label - 3), 3, "...");
  const int filled = std::clamp(int(std::floor(fraction * bar + 1e-9)), 0, bar);
  std::string line = name + " " + num + " [" + std::string(std::size_t(filled), '#') +
                     std::string(std::size_t(bar - filled), '-') + tail;
  if (int(line.size()) > width) line.resize(std::size_t(width));
  return line;
}

struct ProgressReporter::State {
  ProgressOptions o;
  std::mutex m;
  double start = 0;
  bool finished = false;
  std::vector<ProgressStage> plan;
  std::vector<double> before;  // plan weight before stage i, normalised
  double total = 0;
  struct Stage {
    double max = 0, start = 0;
    int plainStep = -1, jsonPercent = -1;
  };
  std::map<std::string, Stage, std::less<>> stages;
  std::string current;
  double job = 0;          // job fraction (plan), monotonic
  std::size_t barLen = 0;  // width of the bar line on screen (0: none)
  std::string barText;
  double lastDraw = -1e300, lastJson = -1e300;
  double lastReport = 0;   // time of the latest report: a new stage started then at the latest
  // Bar ticker
  std::thread ticker;
  std::condition_variable cv;
  bool stop = false;

  double now() const { return o.clock(); }
  // '\r', the line, and blanks over what is left of a longer line before it.
  static std::string overwrite(const std::string& line, std::size_t previous) {
    std::string s(1, '\r');
    s += line;
    if (line.size() < previous) s.append(previous - line.size(), ' ');
    return s;
  }
  void out(std::string_view s) const { o.write(s); }

  int planIndex(std::string_view stage) const {
    for (std::size_t i = 0; i < plan.size(); ++i)
      if (plan[i].name == stage) return int(i);
    return -1;
  }
  const Stage* cur() const {
    auto it = stages.find(current);
    return it == stages.end() ? nullptr : &it->second;
  }
  // The fraction and ETA shown: the job's with a plan, the current stage's without.
  double shownFraction() const {
    if (!plan.empty()) return job;
    const Stage* s = cur();
    return s ? s->max : 0.0;
  }
  double shownEta(double t) const {
    if (!plan.empty()) return etaSeconds(t - start, job);
    const Stage* s = cur();
    return s ? etaSeconds(t - s->start, s->max) : -1.0;
  }
  Snapshot snap(double t) const {
    Snapshot r;
    r.stage = current;
    const Stage* s = cur();
    r.stageFraction = s ? s->max : 0.0;
    r.fraction = shownFraction();
    r.elapsed = t - start;
    r.eta = shownEta(t);
    return r;
  }

  void drawBar(double t) {
    std::string line = formatBarLine(current, shownFraction(), t - start, shownEta(t), o.columns);
    if (line == barText && barLen) return;
    out(overwrite(line, barLen));
    barLen = std::max(barLen, line.size());
    barText = std::move(line);
    lastDraw = t;
  }
  void clearBar() {
    if (!barLen) return;
    std::string s(1, '\r');
    s.append(barLen, ' ');
    s += '\r';
    out(s);
    barLen = 0;
    barText.clear();
  }
  // Decimal rounding that prints short (0.3333, not 0.33330000000000004).
  static double round(double v, double perUnit) { return std::round(v * perUnit) / perUnit; }
  void jsonLine(std::string_view stage, std::optional<double> stageFraction, double fraction, double t, double eta) {
    nlohmann::ordered_json j;  // keys in this order, for people reading along
    j["stage"] = stage;
    if (stageFraction) j["stage_fraction"] = round(*stageFraction, 1e4);
    j["fraction"] = round(fraction, 1e4);
    j["elapsed_s"] = round(t - start, 1e3);
    if (eta >= 0)
      j["eta_s"] = round(eta, 1e3);
    else
      j["eta_s"] = nullptr;
    out(j.dump() + "\n");
    lastJson = t;
  }
  std::string plainLine(const Stage& s, int percent, double t) const {
    std::string line = o.prefix.empty() ? std::string() : o.prefix + ": ";
    char buf[48];
    std::snprintf(buf, sizeof buf, ": %d%% (", percent);
    line += current + buf;
    if (!plan.empty()) {
      std::snprintf(buf, sizeof buf, "job %d%%, ", percentOf(job));
      line += buf;
    }
    line += formatClock(t - (plan.empty() ? s.start : start));
    const double eta = shownEta(t);
    if (eta >= 0) line += ", ETA " + formatClock(eta);
    return line + ")\n";
  }
};

ProgressReporter::ProgressReporter(ProgressOptions options) : state_(std::make_shared<State>()), uncaught_(std::uncaught_exceptions()) {
  State& s = *state_;
  s.o = std::move(options);
  if (!s.o.clock) {
    const auto t0 = std::chrono::steady_clock::now();
    s.o.clock = [t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  }
  if (!s.o.write)
    s.o.write = [](std::string_view t) {
      std::fwrite(t.data(), 1, t.size(), stderr);
      std::fflush(stderr);
    };
  if (s.o.plainStepPercent < 1) s.o.plainStepPercent = 10;
  s.start = s.lastReport = s.now();
}

ProgressReporter::~ProgressReporter() {
  try {
    finish(std::uncaught_exceptions() <= uncaught_);
  } catch (...) {  // a writer that throws must not end the program in a destructor
  }
}

ProgressStyle ProgressReporter::style() const { return state_->o.style; }

void ProgressReporter::setPlan(std::vector<ProgressStage> plan) {
  State& s = *state_;
  std::lock_guard<std::mutex> lock(s.m);
  s.plan.clear();
  for (auto& st : plan)
    if (st.weight > 0 && std::isfinite(st.weight)) s.plan.push_back(std::move(st));
  s.total = 0;
  s.before.clear();
  for (const auto& st : s.plan) {
    s.before.push_back(s.total);
    s.total += st.weight;
  }
}

void ProgressReporter::reportTo(State& s, std::string_view stage, double f) {
  if (std::isnan(f)) return;
  f = std::clamp(f, 0.0, 1.0);
  std::unique_lock<std::mutex> lock(s.m);
  if (s.finished) return;
  const double t = s.now();
  auto it = s.stages.find(stage);
  bool fresh = it == s.stages.end();
  // A stage's clock starts with its first report when that says 0 (it starts now), else at
  // the previous report (or the job's start): its first report came after its first step.
  const double begun = f <= 0.0 ? t : s.lastReport;
  if (fresh) it = s.stages.emplace(std::string(stage), State::Stage{f, begun, -1, -1}).first;
  auto& st = it->second;
  // A finished stage that starts again after another one (the same pipeline run on the next
  // data set) is a new run of it.
  if (!fresh && s.current != stage && st.max >= 1.0 && f < 1.0) {
    st = State::Stage{f, begun, -1, -1};
    fresh = true;
  }
  s.lastReport = t;
  const bool reachedEnd = f >= 1.0 && (fresh || st.max < 1.0);
  st.max = std::max(st.max, f);
  const bool changed = s.current != stage;
  if (changed) s.current = std::string(stage);
  const int pi = s.planIndex(stage);
  if (pi >= 0) s.job = std::max(s.job, (s.before[std::size_t(pi)] + s.plan[std::size_t(pi)].weight * st.max) / s.total);

  switch (s.o.style) {
    case ProgressStyle::None: break;
    case ProgressStyle::Bar:
      if (changed || reachedEnd || t - s.lastDraw >= s.o.redrawSeconds) s.drawBar(t);
      // A finished stage keeps its line (and its time); the next stage starts a new one, and
      // whatever a program prints between stages lands on a clean line.
      if (reachedEnd && s.barLen) {
        s.out("\n");
        s.barLen = 0;
        s.barText.clear();
      }
      if (s.o.tickSeconds > 0 && !s.ticker.joinable()) {
        State* p = &s;
        s.ticker = std::thread([p] {
          std::unique_lock<std::mutex> l(p->m);
          while (!p->stop) {
            p->cv.wait_for(l, std::chrono::duration<double>(p->o.tickSeconds));
            if (p->stop || p->finished) break;
            const double tt = p->now();
            if (p->barLen && tt - p->lastDraw >= 0.9 * p->o.tickSeconds) p->drawBar(tt);
          }
        });
      }
      break;
    case ProgressStyle::Plain: {
      const int step = std::clamp(int(std::floor(st.max * 100.0 / s.o.plainStepPercent + 1e-9)), 0,
                                  100 / s.o.plainStepPercent);
      if (fresh || step > st.plainStep || reachedEnd) {
        st.plainStep = step;
        s.out(s.plainLine(st, percentOf(st.max), t));
      }
      break;
    }
    case ProgressStyle::Json: {
      const int pct = percentOf(st.max);
      if (fresh || reachedEnd || (pct != st.jsonPercent && t - s.lastJson >= s.o.redrawSeconds)) {
        st.jsonPercent = pct;
        s.jsonLine(stage, st.max, s.shownFraction(), t, s.shownEta(t));
      }
      break;
    }
  }
}

void ProgressReporter::logTo(State& s, LogLevel level, std::string_view message) {
  if (level < s.o.minLogLevel) return;
  std::lock_guard<std::mutex> lock(s.m);
  if (s.o.style == ProgressStyle::Json) {
    static constexpr const char* names[] = {"debug", "info", "warning", "error"};
    nlohmann::ordered_json j;
    j["level"] = names[int(level)];
    j["message"] = message;
    s.out(j.dump() + "\n");
    return;
  }
  const bool bar = s.barLen > 0;
  s.clearBar();
  std::string line = s.o.prefix.empty() ? std::string() : s.o.prefix + ": ";
  if (level == LogLevel::Warn) line += "warning: ";
  if (level == LogLevel::Error) line += "error: ";
  line.append(message);
  s.out(line + "\n");
  if (bar && !s.finished) s.drawBar(s.now());
}

void ProgressReporter::finishOn(State& s, bool ok) {
  {
    std::lock_guard<std::mutex> lock(s.m);
    if (s.finished) return;
    s.finished = true;
    s.stop = true;
    const double t = s.now();
    if (s.o.style == ProgressStyle::Bar && s.barLen) {
      if (ok) {
        // The last line says how long the job took: 100 %, no ETA.
        if (!s.plan.empty()) s.job = 1.0;
        if (auto it = s.stages.find(s.current); it != s.stages.end()) it->second.max = 1.0;
        std::string line = formatBarLine(s.current, 1.0, t - s.start, 0.0, s.o.columns);
        if (const auto e = line.rfind(" ETA"); e != std::string::npos) line.resize(e);
        s.out(State::overwrite(line, s.barLen) + "\n");
      } else {
        s.out("\n");
      }
      s.barLen = 0;
    }
    if (s.o.style == ProgressStyle::Json) {
      if (ok)
        s.jsonLine("done", std::nullopt, 1.0, t, 0.0);
      else
        s.jsonLine("aborted", std::nullopt, s.shownFraction(), t, -1.0);
    }
  }
  s.cv.notify_all();
  if (s.ticker.joinable()) s.ticker.join();
}

void ProgressReporter::report(std::string_view stage, double f) { reportTo(*state_, stage, f); }
void ProgressReporter::log(LogLevel level, std::string_view message) { logTo(*state_, level, message); }
void ProgressReporter::finish(bool ok) { finishOn(*state_, ok); }

Sinks ProgressReporter::sinks() const {
  // The sinks hold the state, not the reporter: a copy may outlive it (reports after finish()
  // are dropped; log lines still print).
  Sinks k;
  std::shared_ptr<State> st = state_;
  k.progress = [st](std::string_view stage, double f) { reportTo(*st, stage, f); };
  k.log = [st](LogLevel l, std::string_view m) { logTo(*st, l, m); };
  return k;
}

ProgressReporter::Snapshot ProgressReporter::snapshot() const {
  std::lock_guard<std::mutex> lock(state_->m);
  return state_->snap(state_->now());
}

}  // namespace ll
