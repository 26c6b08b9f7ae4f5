#pragma once
// The result table of an evaluation: metric / target / measured / ok, printed as Markdown.
#include <string>
#include <vector>

namespace ll::report {

// A target on a measured number: "<op> <value>" with op one of >=, <=, >, <.
struct Target {
  std::string op;  // empty: no target (a reported number)
  double value = 0;
  std::string written;  // as the data file writes it (">= 0.80"), shown in the table
  bool met(double x) const;
  std::string text() const;  // ">= 0.95"; "(report)" without a target
};

// Parses ">= 0.95" (spaces optional). Throws InputError(file, field, ...) otherwise.
Target parseTarget(const std::string& text, const std::string& file, const std::string& field);

struct EvalRow {
  std::string metric, target, measured;
  int pass = -1;  // -1 no target, 0 not met, 1 met
};

struct EvalTable {
  std::vector<EvalRow> rows;
  // A measured number, formatted with `digits` decimals, against `target` (none: a report).
  const EvalRow& add(std::string metric, const Target& target, double value, int digits);
  // A measured text without a target ("-" in the target column).
  const EvalRow& info(std::string metric, std::string value);
  std::string markdown() const;
  bool allTargetsMet() const;
};

}  // namespace ll::report
