// Error types shared by every stage. The exit code a failure maps to lives here:
// 2 for bad input (job file, mesh, command line), 1 for internal failures and instability.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace pba {

// Where in an input file something is: printed as "file:line:column".
struct FileLoc {
  std::string file;
  int line = 0;
  int column = 0;

  std::string str() const {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
    return s;
  }
};

// Bad input: the user can fix it. Exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  InputError(const FileLoc& loc, const std::string& what)
      : std::runtime_error(loc.str() + ": " + what) {}
};

// An internal invariant failed, or a resource (disk, GL, codec) failed. Exit code 1.
class InternalError : public std::runtime_error {
 public:
  explicit InternalError(const std::string& what) : std::runtime_error(what) {}
};

// The simulation became unstable; the message names frame, time, phyxel and quantity. Exit code 1.
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {
template <typename A, typename B>
[[noreturn]] void check_failed(const char* expr, const A& a, const B& b, const char* file,
                               int line) {
  std::ostringstream s;
  s << file << ":" << line << ": check failed: " << expr << " (" << a << " vs " << b << ")";
  throw InternalError(s.str());
}
}  // namespace detail

}  // namespace pba

// CHECK-style assertions that print both values; always on (they guard cheap invariants).
#define PBA_CHECK(cond)                                                                   \
  do {                                                                                    \
    if (!(cond))                                                                          \
      throw ::pba::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                 ": check failed: " #cond);                               \
  } while (0)
#define PBA_CHECK_OP(a, op, b)                                                            \
  do {                                                                                    \
    const auto& pba_a_ = (a);                                                             \
    const auto& pba_b_ = (b);                                                             \
    if (!(pba_a_ op pba_b_))                                                              \
      ::pba::detail::check_failed(#a " " #op " " #b, pba_a_, pba_b_, __FILE__, __LINE__); \
  } while (0)
#define PBA_CHECK_EQ(a, b) PBA_CHECK_OP(a, ==, b)
#define PBA_CHECK_LT(a, b) PBA_CHECK_OP(a, <, b)
#define PBA_CHECK_LE(a, b) PBA_CHECK_OP(a, <=, b)
