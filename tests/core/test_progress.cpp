// The progress renderers (core/progress_reporter.hpp) on a fake clock: plain lines at the right
// steps, JSON lines that parse, a bar that fits 80 columns and redraws at most 10 times a
// second, the ETA of weighted stages, a percent that never goes back, several threads at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/progress_reporter.hpp"
#include "core/progress_terminal.hpp"

using namespace ll;

namespace {

struct Harness {
  double t = 0;
  std::string text;
  ProgressOptions options(ProgressStyle style, std::string prefix = "job") {
    ProgressOptions o;
    o.style = style;
    o.prefix = std::move(prefix);
    o.clock = [this] { return t; };
    o.write = [this](std::string_view s) { text += s; };
    return o;
  }
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

// What a terminal shows of each line: the text after the last '\r' of each '\n'-ended piece,
// and every '\r'-separated redraw as well.
std::vector<std::string> redraws(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == '\r' || c == '\n') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace

TEST(Progress, ModeNames) {
  EXPECT_EQ(parseProgressMode("auto"), ProgressMode::Auto);
  EXPECT_EQ(parseProgressMode("bar"), ProgressMode::Bar);
  EXPECT_EQ(parseProgressMode("plain"), ProgressMode::Plain);
  EXPECT_EQ(parseProgressMode("json"), ProgressMode::Json);
  EXPECT_EQ(parseProgressMode("none"), ProgressMode::None);
  EXPECT_FALSE(parseProgressMode("fancy"));
  EXPECT_EQ(resolveProgressStyle(ProgressMode::Json, true), ProgressStyle::None);  // --quiet wins
  EXPECT_EQ(resolveProgressStyle(ProgressMode::Json, false), ProgressStyle::Json);
  EXPECT_EQ(resolveProgressStyle(ProgressMode::Plain, false), ProgressStyle::Plain);
}

TEST(Progress, ClockAndEta) {
  EXPECT_EQ(formatClock(0), "0:00");
  EXPECT_EQ(formatClock(59.9), "0:59");
  EXPECT_EQ(formatClock(61), "1:01");
  EXPECT_EQ(formatClock(3600 + 120 + 5), "1:02:05");
  EXPECT_EQ(formatClock(-1), "--:--");
  EXPECT_DOUBLE_EQ(etaSeconds(10, 0.25), 30.0);
  EXPECT_DOUBLE_EQ(etaSeconds(10, 0.5), 10.0);
  EXPECT_DOUBLE_EQ(etaSeconds(10, 1.0), 0.0);
  EXPECT_LT(etaSeconds(10, 0.001), 0.0);  // unknown below 0.5 %
}

TEST(Progress, PlainLinesAtTenPercentStepsAndStageStarts) {
  Harness h;
  ProgressReporter r(h.options(ProgressStyle::Plain));
  for (double f : {0.0, 0.05, 0.1, 0.15, 0.25, 0.26, 0.5, 0.99, 1.0, 1.0}) {
    h.t += 1;
    r.report("a", f);
  }
  h.t += 1;
  r.report("b", 0.0);
  r.report("b", 1.0);
  r.finish();
  const auto ls = lines(h.text);
  ASSERT_EQ(ls.size(), 8u) << h.text;
  const char* expect[] = {"job: a: 0% (", "job: a: 10% (", "job: a: 25% (", "job: a: 50% (", "job: a: 99% (",
                          "job: a: 100% (", "job: b: 0% (", "job: b: 100% ("};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(ls[std::size_t(i)].rfind(expect[i], 0), 0u) << ls[std::size_t(i)];
  // a: 25 % at t = 5 s, 4 s after its first report (0 %, so it started then):
  // elapsed 0:04, ETA 4 * 0.75 / 0.25 = 12 s.
  EXPECT_EQ(ls[2], "job: a: 25% (0:04, ETA 0:12)");
  EXPECT_EQ(ls[5], "job: a: 100% (0:08, ETA 0:00)");
  EXPECT_EQ(ls[6], "job: b: 0% (0:00)");
  // A stage whose first report is past 0 started at the report before it (b's last, t = 11).
  h.t = 15;
  ProgressReporter r2(h.options(ProgressStyle::Plain, "two"));  // job starts at t = 15
  h.t = 20;
  r2.report("frames", 0.25);
  EXPECT_NE(h.text.find("two: frames: 25% (0:05, ETA 0:15)"), std::string::npos) << h.text;
}

TEST(Progress, JsonLinesParseAndEndWithDone) {
  Harness h;
  {
    ProgressReporter r(h.options(ProgressStyle::Json));
    for (int i = 0; i <= 40; ++i) {
      h.t = 0.05 * i;  // 20 reports a second: throttled to 10 lines a second
      r.report("stage one", i / 40.0);
    }
    r.log(LogLevel::Info, "a \"quoted\" note");
    h.t = 3.0;
    r.report("stage two", 0.5);
  }  // the destructor finishes: "done"
  const auto ls = lines(h.text);
  ASSERT_GE(ls.size(), 5u);
  double last = -1;
  int progressLines = 0;
  for (const auto& l : ls) {
    const auto j = nlohmann::json::parse(l);  // throws (fails the test) on a bad line
    if (j.contains("level")) {
      EXPECT_EQ(j["level"], "info");
      EXPECT_EQ(j["message"], "a \"quoted\" note");
      continue;
    }
    ++progressLines;
    for (const char* k : {"stage", "fraction", "elapsed_s", "eta_s"}) EXPECT_TRUE(j.contains(k)) << k << " in " << l;
    if (j["stage"] == "stage one") {
      EXPECT_GE(j["fraction"].get<double>(), last);
      last = j["fraction"].get<double>();
    }
  }
  // stage one: its start, at most one line per 0.1 s of its 2 s, its end; stage two; done.
  EXPECT_LE(progressLines, 1 + 20 + 1 + 1 + 1);
  // Keys in a fixed order, numbers short.
  EXPECT_EQ(ls.front(), R"({"stage":"stage one","stage_fraction":0.0,"fraction":0.0,"elapsed_s":0.0,"eta_s":null})");
  const auto first = nlohmann::json::parse(ls.front());
  EXPECT_EQ(first["stage"], "stage one");
  EXPECT_TRUE(first["eta_s"].is_null());  // 0 % done: unknown
  const auto done = nlohmann::json::parse(ls.back());
  EXPECT_EQ(done["stage"], "done");
  EXPECT_DOUBLE_EQ(done["fraction"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(done["elapsed_s"].get<double>(), 3.0);
  // stage two at 50 %, 0 s after it started: ETA 0; stage one's end: fraction 1, ETA 0.
  bool sawEnd = false;
  for (const auto& l : ls) {
    const auto j = nlohmann::json::parse(l);
    if (j.value("stage", "") == "stage one" && j["fraction"] == 1.0) {
      sawEnd = true;
      EXPECT_DOUBLE_EQ(j["eta_s"].get<double>(), 0.0);
      EXPECT_DOUBLE_EQ(j["elapsed_s"].get<double>(), 2.0);
    }
  }
  EXPECT_TRUE(sawEnd);
}

TEST(Progress, JsonSaysAbortedWhenTheJobThrows) {
  Harness h;
  try {
    ProgressReporter r(h.options(ProgressStyle::Json));
    r.report("x", 0.3);
    throw std::runtime_error("bad input");
  } catch (const std::runtime_error&) {
  }
  const auto ls = lines(h.text);
  ASSERT_EQ(ls.size(), 2u) << h.text;
  const auto j = nlohmann::json::parse(ls.back());
  EXPECT_EQ(j["stage"], "aborted");
  EXPECT_NEAR(j["fraction"].get<double>(), 0.3, 1e-9);
}

TEST(Progress, BarLineFitsEightyColumns) {
  for (const std::string stage : {"", "gradients", "a stage name far longer than any bar could ever show in full"})
    for (double f : {0.0, 0.004, 0.5, 0.999, 1.0})
      for (double el : {0.0, 59.0, 3599.0, 36000.0 * 27}) {
        const std::string l = formatBarLine(stage, f, el, el * 2, 80);
        EXPECT_LT(l.size(), 80u) << l;
        EXPECT_NE(l.find('%'), std::string::npos) << l;
      }
  EXPECT_EQ(formatBarLine("seg", 0.5, 65, 30, 80).substr(0, 10), "seg  50% [");
  const std::string l = formatBarLine("seg", 0.5, 65, 30, 80);
  EXPECT_NE(l.find("] 1:05 ETA 0:30"), std::string::npos) << l;
  // Half of the bar is filled.
  const auto a = l.find('['), b = l.find(']');
  const std::string bar = l.substr(a + 1, b - a - 1);
  EXPECT_EQ(std::count(bar.begin(), bar.end(), '#'), std::ptrdiff_t(bar.size() / 2)) << bar;
  EXPECT_LT(formatBarLine("x", 0.5, 1, 1, 30).size(), 30u);
}

TEST(Progress, BarRedrawsInPlaceAtMostTenTimesASecond) {
  Harness h;
  ProgressReporter r(h.options(ProgressStyle::Bar));
  for (int i = 0; i < 1000; ++i) {
    h.t = 0.001 * i;  // 1000 reports in one second
    r.report("render", i / 1000.0);
  }
  const std::string during = h.text;
  EXPECT_EQ(during.find('\n'), std::string::npos) << "no newline before the stage ends";
  const auto draws = std::count(during.begin(), during.end(), '\r');
  EXPECT_GE(draws, 9);
  EXPECT_LE(draws, 11);
  h.t = 2.0;
  r.finish();
  EXPECT_EQ(h.text.back(), '\n');
  for (const auto& l : redraws(h.text)) EXPECT_LT(l.size(), 80u) << l;
  const auto shown = redraws(h.text);
  EXPECT_EQ(shown.back().rfind("render 100% [", 0), 0u) << shown.back();
  EXPECT_NE(shown.back().find("] 0:02"), std::string::npos) << shown.back();
}

TEST(Progress, BarFinishedStageKeepsItsLineAndLogsGoAbove) {
  Harness h;
  ProgressReporter r(h.options(ProgressStyle::Bar, "layerlens mri"));
  r.report("read", 0.0);
  h.t = 1;
  r.report("read", 1.0);  // ends its line
  h.t = 2;
  r.report("segmentation", 0.4);
  r.log(LogLevel::Info, "a note");
  r.log(LogLevel::Warn, "careful");
  h.t = 3;
  r.finish();
  const auto ls = lines(h.text);
  ASSERT_EQ(ls.size(), 4u) << h.text;
  auto visible = [](const std::string& l) { return l.substr(l.rfind('\r') == std::string::npos ? 0 : l.rfind('\r') + 1); };
  EXPECT_EQ(visible(ls[0]).rfind("read 100% [", 0), 0u) << ls[0];
  // The bar is blanked, the note printed on its own line, the bar drawn again after it.
  EXPECT_EQ(visible(ls[1]), "layerlens mri: a note") << ls[1];
  EXPECT_EQ(visible(ls[2]).rfind("layerlens mri: warning: careful", 0), 0u) << ls[2];
  EXPECT_EQ(visible(ls[3]).rfind("segmentation 100% [", 0), 0u) << ls[3];
}

TEST(Progress, WeightedPlanGivesOnePercentAndEta) {
  Harness h;
  ProgressReporter r(h.options(ProgressStyle::None));
  r.setPlan({{"a", 1.0}, {"b", 3.0}});
  h.t = 10;
  r.report("a", 1.0);
  auto s = r.snapshot();
  EXPECT_DOUBLE_EQ(s.fraction, 0.25);
  EXPECT_DOUBLE_EQ(s.eta, 30.0);  // 10 s for a quarter: 30 s to go
  h.t = 20;
  r.report("b", 0.5);
  s = r.snapshot();
  EXPECT_DOUBLE_EQ(s.fraction, 0.625);  // (1 + 3 * 0.5) / 4
  EXPECT_DOUBLE_EQ(s.stageFraction, 0.5);
  EXPECT_DOUBLE_EQ(s.eta, 20.0 * 0.375 / 0.625);
  // A stage outside the plan shows its name but does not move the job; a late report of an
  // earlier stage does not take it back.
  r.report("gradients", 0.9);
  EXPECT_EQ(r.snapshot().stage, "gradients");
  EXPECT_DOUBLE_EQ(r.snapshot().fraction, 0.625);
  r.report("a", 0.1);
  EXPECT_DOUBLE_EQ(r.snapshot().fraction, 0.625);
  r.report("b", 1.0);
  EXPECT_DOUBLE_EQ(r.snapshot().fraction, 1.0);
  EXPECT_EQ(h.text, "");  // None prints no progress
}

TEST(Progress, PercentNeverGoesBackWithinAStage) {
  Harness h;
  ProgressReporter r(h.options(ProgressStyle::Plain));
  for (double f : {0.3, 0.1, 0.35, 0.2, 0.45, 0.4}) r.report("s", f);
  EXPECT_DOUBLE_EQ(r.snapshot().stageFraction, 0.45);
  const auto ls = lines(h.text);
  ASSERT_EQ(ls.size(), 2u) << h.text;  // 30 %, then 45 % (a new 10 % step); nothing for the late ones
  EXPECT_EQ(ls[0].rfind("job: s: 30%", 0), 0u);
  EXPECT_EQ(ls[1].rfind("job: s: 45%", 0), 0u);
  // Out-of-range and NaN reports are clamped or dropped.
  r.report("s", std::nan(""));
  r.report("s", -3);
  EXPECT_DOUBLE_EQ(r.snapshot().stageFraction, 0.45);
  // A stage that finished and starts again after another one is a new run.
  r.report("s", 1.0);
  r.report("t", 1.0);
  r.report("s", 0.2);
  EXPECT_DOUBLE_EQ(r.snapshot().stageFraction, 0.2);
}

TEST(Progress, QuietLogLevelAndNone) {
  Harness h;
  ProgressOptions o = h.options(ProgressStyle::None, "x");
  o.minLogLevel = LogLevel::Warn;
  ProgressReporter r(o);
  Sinks s = r.sinks();
  s.report("a", 0.5);
  s.info("hidden");
  s.warn("shown");
  r.finish();
  EXPECT_EQ(h.text, "x: warning: shown\n");
}

TEST(Progress, SinksOutliveTheReporter) {
  Harness h;
  Sinks s;
  {
    ProgressReporter r(h.options(ProgressStyle::Plain));
    s = r.sinks();
    s.report("a", 0.5);
  }
  const std::string before = h.text;
  s.report("a", 1.0);  // after finish: dropped, no crash
  EXPECT_EQ(h.text, before);
}

TEST(Progress, ManyThreadsReportAtOnce) {
  for (ProgressStyle style : {ProgressStyle::Plain, ProgressStyle::Json, ProgressStyle::Bar}) {
    std::string text;
    ProgressOptions o;
    o.style = style;
    o.prefix = "mt";
    o.redrawSeconds = 0;  // every report may draw: the most contention
    o.tickSeconds = style == ProgressStyle::Bar ? 0.001 : 0;
    o.write = [&text](std::string_view s) { text += s; };  // unguarded: the reporter serialises writes
    {
      ProgressReporter r(o);
      Sinks sinks = r.sinks();
      std::atomic<int> done{0};
      std::vector<std::thread> th;
      for (int k = 0; k < 8; ++k)
        th.emplace_back([&] {
          for (int i = 0; i < 500; ++i) sinks.report("shared", double(done.fetch_add(1) + 1) / 4000.0);
          sinks.info("worker done");
        });
      for (auto& t : th) t.join();
      EXPECT_DOUBLE_EQ(r.snapshot().stageFraction, 1.0);
    }
    if (style == ProgressStyle::Plain) {
      int notes = 0, prev = -1, count = 0;
      for (const auto& l : lines(text)) {
        if (l == "mt: worker done") {
          ++notes;
          continue;
        }
        int p = -1;
        ASSERT_EQ(std::sscanf(l.c_str(), "mt: shared: %d%%", &p), 1) << l;
        EXPECT_GT(p, prev) << l;  // strictly increasing: no line twice, none out of order
        prev = p;
        ++count;
      }
      EXPECT_EQ(notes, 8);
      EXPECT_EQ(prev, 100);
      EXPECT_LE(count, 11);
    }
    if (style == ProgressStyle::Json) {
      double prev = -1;
      for (const auto& l : lines(text)) {
        const auto j = nlohmann::json::parse(l);
        if (j.contains("level") || j["stage"] == "done") continue;
        EXPECT_GE(j["stage_fraction"].get<double>(), prev);
        prev = j["stage_fraction"].get<double>();
      }
      EXPECT_EQ(nlohmann::json::parse(lines(text).back())["stage"], "done");
    }
    if (style == ProgressStyle::Bar) {
      for (const auto& l : redraws(text)) EXPECT_LT(l.size(), 80u) << l;
    }
  }
}
