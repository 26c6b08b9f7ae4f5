#include "core/error.hpp"

namespace ll {

std::string formatInputMessage(const std::string& file, const std::string& field, const std::string& msg) {
  std::string s;
  if (!file.empty()) s += file + ": ";
  if (!field.empty()) s += field + ": ";
  s += msg;
  return s;
}

void checkFailed(const char* expr, const char* file, int line, const std::string& detail) {
  std::string s = std::string("internal check failed: ") + expr + " at " + file + ":" + std::to_string(line);
  if (!detail.empty()) s += " (" + detail + ")";
  throw Error(ErrorKind::Internal, s);
}

}  // namespace ll
