#include "core/progress_terminal.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace ll {

bool stderrIsTerminal() {
  if (!isatty(STDERR_FILENO)) return false;
  const char* term = std::getenv("TERM");
  return !(term && std::strcmp(term, "dumb") == 0);
}

int stderrColumns() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 20) return int(w.ws_col);
  if (const char* c = std::getenv("COLUMNS")) {
    const int n = std::atoi(c);
    if (n >= 20) return n;
  }
  return 80;
}

ProgressStyle resolveProgressStyle(ProgressMode mode, bool quiet) {
  if (quiet) return ProgressStyle::None;
  switch (mode) {
    case ProgressMode::Auto: return stderrIsTerminal() ? ProgressStyle::Bar : ProgressStyle::Plain;
    case ProgressMode::Bar: return ProgressStyle::Bar;
    case ProgressMode::Plain: return ProgressStyle::Plain;
    case ProgressMode::Json: return ProgressStyle::Json;
    case ProgressMode::None: return ProgressStyle::None;
  }
  return ProgressStyle::Plain;
}

std::shared_ptr<ProgressReporter> makeStderrProgress(ProgressStyle style, std::string prefix, bool quiet) {
  ProgressOptions o;
  o.style = quiet ? ProgressStyle::None : style;
  o.prefix = std::move(prefix);
  o.minLogLevel = quiet ? LogLevel::Warn : LogLevel::Info;
  if (o.style == ProgressStyle::Bar) {
    o.columns = stderrColumns();
    o.tickSeconds = 0.5;
  }
  return std::make_shared<ProgressReporter>(std::move(o));
}

}  // namespace ll
