#pragma once
// The reporter a command-line program puts on stderr: the style --progress / --quiet ask for,
// with `auto` a bar on a terminal and plain lines elsewhere (CI logs, pipes, files).
#include <memory>
#include <string>

#include "core/progress_reporter.hpp"

namespace ll {

// stderr is a terminal that can redraw a line (isatty, TERM not "dumb").
bool stderrIsTerminal();
// Columns of the terminal on stderr (TIOCGWINSZ, else $COLUMNS, else 80).
int stderrColumns();
// quiet: None. Auto: Bar on a terminal, else Plain.
ProgressStyle resolveProgressStyle(ProgressMode mode, bool quiet);
// A reporter on stderr. quiet: no progress and only warnings and errors among the log lines.
// The bar redraws twice a second between reports, so its clock keeps running.
std::shared_ptr<ProgressReporter> makeStderrProgress(ProgressStyle style, std::string prefix, bool quiet);

}  // namespace ll
