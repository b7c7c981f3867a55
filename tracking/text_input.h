// text_input.h: the lines of a text file, plain or gzip-compressed, as a trace reader sees them.
//
// Models: a whole file read into memory and handed out line by line with its 1-based line number. Gzip
// is recognised by its magic bytes (1f 8b), not by the name, and inflated with zlib (concatenated
// members too); a truncated or corrupt stream is an error, never a short file. A UTF-8 byte-order mark
// on the first line is skipped; LF and CRLF endings both work, and mixing them (libsurvive: LF headers,
// CRLF data) is fine. NUL bytes are rejected as binary data. Also the small field helpers every reader
// shares: splitting on a delimiter, and strict number parsing (the whole field must be a number).
// Ignores: encodings other than UTF-8/ASCII, and files too large for memory (traces are megabytes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mtp::tracking {

class TextInput {
 public:
  // Reads the whole file; throws TraceError "file: problem" when it cannot be opened or inflated.
  explicit TextInput(const std::filesystem::path& file);
  // For tests and in-memory data: `name` is used in messages.
  static TextInput from_string(std::string text, std::filesystem::path name);

  // The next line without its end-of-line (LF or CRLF); false at the end of the file.
  bool next(std::string_view& line);
  std::int64_t line_number() const { return line_no_; }  // of the line last returned
  bool line_had_cr() const { return had_cr_; }
  bool was_gzip() const { return gzip_; }
  const std::filesystem::path& file() const { return file_; }
  const std::string& contents() const { return text_; }
  // Throws TraceError "file:line: problem" at the line last returned.
  [[noreturn]] void fail(std::string_view problem) const;

 private:
  TextInput() = default;
  std::filesystem::path file_;
  std::string text_;
  std::size_t pos_ = 0;
  std::int64_t line_no_ = 0;
  bool had_cr_ = false, gzip_ = false;
};

// Splits on `delim`; ' ' means runs of blanks (spaces or tabs) with leading/trailing ones ignored.
void split_fields(std::string_view line, char delim, std::vector<std::string_view>& out);
std::string_view trim(std::string_view s);

// The whole field (blanks around it allowed) as a double, or nullopt. Accepts a leading '+', "nan",
// "inf"; rejects "", "1.2x", "0x10".
std::optional<double> parse_double(std::string_view field);
std::optional<std::int64_t> parse_int(std::string_view field);
// A decimal number of `unit_ns`-nanosecond units, converted to integer nanoseconds without going
// through a double when it is written in plain decimal (so 1403636579.763555584 s stays exact);
// exponent notation falls back to a double. nullopt for a malformed or out-of-range field.
std::optional<std::int64_t> parse_decimal_ns(std::string_view field, std::int64_t unit_ns);

}  // namespace mtp::tracking
