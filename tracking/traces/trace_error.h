// trace_error.h: the error a trace reader throws for bad input.
//
// Models: one exception type for every recorded-trace problem (unreadable file, corrupt gzip, a malformed
// or implausible row), whose message is located the way a compiler's is: "file:line: problem" (or
// "file: problem" when no line applies). Callers print what() and exit non-zero. Ignores: recovery; a
// reader that throws has produced no partial result.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mtp::tracking {

class TraceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line: problem", or "file: problem" for line <= 0.
std::string located(const std::filesystem::path& file, std::int64_t line, std::string_view problem);
[[noreturn]] void fail_at(const std::filesystem::path& file, std::int64_t line, std::string_view problem);

}  // namespace mtp::tracking
