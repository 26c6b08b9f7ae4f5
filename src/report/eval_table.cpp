#include "report/eval_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/error.hpp"

namespace ll::report {

bool Target::met(double x) const {
  if (op == ">=") return x >= value;
  if (op == "<=") return x <= value;
  if (op == ">") return x > value;
  if (op == "<") return x < value;
  return true;
}

std::string Target::text() const {
  if (op.empty()) return "(report)";
  if (!written.empty()) return written;
  char b[64];
  std::snprintf(b, sizeof b, "%s %g", op.c_str(), value);
  return b;
}

Target parseTarget(const std::string& text, const std::string& file, const std::string& field) {
  std::size_t i = text.find_first_not_of(' ');
  Target t;
  static const std::string ops[] = {">=", "<=", ">", "<"};
  for (const std::string& op : ops)
    if (i != std::string::npos && text.compare(i, op.size(), op) == 0) {
      t.op = op;
      i += op.size();
      break;
    }
  const char* start = i == std::string::npos ? "" : text.c_str() + i;
  char* end = nullptr;
  t.value = std::strtod(start, &end);
  const bool rest = end && std::string(end).find_first_not_of(' ') == std::string::npos;
  if (t.op.empty() || end == start || !rest || !std::isfinite(t.value))
    throw InputError(file, field,
                     "expected a target \"OP NUMBER\" with OP one of >=, <=, >, <; got \"" + text + "\"");
  t.written = text.substr(text.find_first_not_of(' '));
  t.written.erase(t.written.find_last_not_of(' ') + 1);
  return t;
}

const EvalRow& EvalTable::add(std::string metric, const Target& target, double value, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, value);
  rows.push_back({std::move(metric), target.text(), b, target.op.empty() ? -1 : (target.met(value) ? 1 : 0)});
  return rows.back();
}

const EvalRow& EvalTable::info(std::string metric, std::string value) {
  rows.push_back({std::move(metric), "-", std::move(value), -1});
  return rows.back();
}

std::string EvalTable::markdown() const {
  std::ostringstream s;
  s << "| metric | target | measured | ok |\n|---|---|---|---|\n";
  for (const EvalRow& r : rows)
    s << "| " << r.metric << " | " << r.target << " | " << r.measured << " | "
      << (r.pass < 0 ? "" : (r.pass ? "yes" : "**no**")) << " |\n";
  return s.str();
}

bool EvalTable::allTargetsMet() const {
  for (const EvalRow& r : rows)
    if (r.pass == 0) return false;
  return true;
}

}  // namespace ll::report
