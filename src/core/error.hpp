#pragma once
// Typed errors. Bad input is an ll::InputError naming the file, the field and what was
// expected; the CLI prints it as one line and exits 2. Programmer errors use LL_CHECK.
#include <sstream>
#include <stdexcept>
#include <string>

namespace ll {

enum class ErrorKind { Input, Io, Unsupported, Internal };

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string what) : std::runtime_error(std::move(what)), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

// "FILE: FIELD: expected X, got Y" style message. Any part may be empty.
std::string formatInputMessage(const std::string& file, const std::string& field, const std::string& msg);

class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& msg)
      : Error(ErrorKind::Input, formatInputMessage(file, field, msg)), file_(file), field_(field) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
};

class UnsupportedError : public Error {
 public:
  UnsupportedError(const std::string& file, const std::string& field, const std::string& msg)
      : Error(ErrorKind::Unsupported, formatInputMessage(file, field, msg)) {}
};

[[noreturn]] void checkFailed(const char* expr, const char* file, int line, const std::string& detail);

}  // namespace ll

// Programmer-error check that prints both operands.
#define LL_CHECK(cond)                                                    \
  do {                                                                    \
    if (!(cond)) ::ll::checkFailed(#cond, __FILE__, __LINE__, std::string()); \
  } while (0)
#define LL_CHECK_OP(a, op, b)                                                             \
  do {                                                                                    \
    const auto& ll_a_ = (a);                                                              \
    const auto& ll_b_ = (b);                                                              \
    if (!(ll_a_ op ll_b_)) {                                                              \
      std::ostringstream ll_os_;                                                          \
      ll_os_ << #a " = " << ll_a_ << ", " #b " = " << ll_b_;                             \
      ::ll::checkFailed(#a " " #op " " #b, __FILE__, __LINE__, ll_os_.str());             \
    }                                                                                     \
  } while (0)
#define LL_CHECK_EQ(a, b) LL_CHECK_OP(a, ==, b)
#define LL_CHECK_LT(a, b) LL_CHECK_OP(a, <, b)
#define LL_CHECK_LE(a, b) LL_CHECK_OP(a, <=, b)
