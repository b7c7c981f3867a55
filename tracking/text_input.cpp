#include "tracking/text_input.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "sim/core/int128.h"
#include "tracking/trace_error.h"

namespace mtp::tracking {

std::string located(const std::filesystem::path& file, std::int64_t line, std::string_view problem) {
  std::string s = file.string();
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  s += problem;
  return s;
}

void fail_at(const std::filesystem::path& file, std::int64_t line, std::string_view problem) {
  throw TraceError(located(file, line, problem));
}

namespace {

std::string read_raw(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail_at(file, 0, "is a directory, not a trace file");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_at(file, 0, std::string("cannot open: ") + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail_at(file, 0, "read error");
  return data;
}

// Inflates every gzip member of `data`; a stream that ends early or fails its CRC is an error.
std::string gunzip(const std::string& data, const std::filesystem::path& file) {
  std::string out;
  out.reserve(data.size() * 4);
  z_stream zs{};
  if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) fail_at(file, 0, "zlib initialisation failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  char buf[1 << 16];
  for (;;) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    const int rc = inflate(&zs, Z_NO_FLUSH);
    out.append(buf, sizeof buf - zs.avail_out);
    if (rc == Z_STREAM_END) {
      // Another member may follow (concatenated gzip); trailing zero padding is tolerated.
      if (zs.avail_in == 0) break;
      if (zs.avail_in >= 2 && zs.next_in[0] == 0x1f && zs.next_in[1] == 0x8b) {
        inflateReset(&zs);
        continue;
      }
      bool zeros = true;
      for (uInt i = 0; i < zs.avail_in; ++i) zeros = zeros && zs.next_in[i] == 0;
      if (!zeros) {
        inflateEnd(&zs);
        fail_at(file, 0, "gzip: unexpected data after the end of the compressed stream");
      }
      break;
    }
    if (rc == Z_OK) continue;
    const std::string msg = zs.msg ? zs.msg : "";
    inflateEnd(&zs);
    if (rc == Z_BUF_ERROR) fail_at(file, 0, "gzip: truncated (the compressed stream ends early)");
    fail_at(file, 0, "gzip: corrupt data (" + (msg.empty() ? "zlib error " + std::to_string(rc) : msg) + ")");
  }
  inflateEnd(&zs);
  return out;
}

}  // namespace

TextInput::TextInput(const std::filesystem::path& file) : file_(file) {
  text_ = read_raw(file);
  if (text_.size() >= 2 && static_cast<unsigned char>(text_[0]) == 0x1f &&
      static_cast<unsigned char>(text_[1]) == 0x8b) {
    gzip_ = true;
    text_ = gunzip(text_, file);
  }
  if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
}

TextInput TextInput::from_string(std::string text, std::filesystem::path name) {
  TextInput t;
  t.file_ = std::move(name);
  t.text_ = std::move(text);
  if (t.text_.size() >= 3 && t.text_.compare(0, 3, "\xEF\xBB\xBF") == 0) t.pos_ = 3;
  return t;
}

bool TextInput::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t nl = text_.find('\n', pos_);
  const std::size_t end = nl == std::string::npos ? text_.size() : nl;
  std::string_view l(text_.data() + pos_, end - pos_);
  pos_ = nl == std::string::npos ? text_.size() : nl + 1;
  ++line_no_;
  had_cr_ = !l.empty() && l.back() == '\r';
  if (had_cr_) l.remove_suffix(1);
  if (l.find('\0') != std::string_view::npos) fail("NUL byte in the line: binary data, not a text trace");
  line = l;
  return true;
}

void TextInput::fail(std::string_view problem) const {
  fail_at(file_, line_no_, problem);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void split_fields(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  if (delim == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      out.push_back(line.substr(i, j - i));
      i = j;
    }
    return;
  }
  std::size_t start = 0;
  for (;;) {
    const std::size_t d = line.find(delim, start);
    if (d == std::string_view::npos) {
      out.push_back(line.substr(start));
      return;
    }
    out.push_back(line.substr(start, d - start));
    start = d + 1;
  }
}

std::optional<double> parse_double(std::string_view f) {
  f = trim(f);
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  if (f.empty()) return std::nullopt;
  double v = 0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    // Overflow to infinity is a value (checked later as non-finite); underflow is zero.
    const bool neg = f.front() == '-';
    const auto e = f.find_first_of("eE");
    const bool big = e != std::string_view::npos && f.substr(e + 1).find('-') == std::string_view::npos;
    if (p != f.data() + f.size()) return std::nullopt;
    return big ? (neg ? -HUGE_VAL : HUGE_VAL) : 0.0;
  }
  if (ec != std::errc() || p != f.data() + f.size()) return std::nullopt;
  return v;
}

std::optional<std::int64_t> parse_int(std::string_view f) {
  f = trim(f);
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  if (f.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || p != f.data() + f.size()) return std::nullopt;
  return v;
}

std::optional<std::int64_t> parse_decimal_ns(std::string_view f, std::int64_t unit_ns) {
  f = trim(f);
  if (f.find_first_of("eEnNiI") != std::string_view::npos) {
    const auto d = parse_double(f);
    if (!d || !std::isfinite(*d)) return std::nullopt;
    const long double ns = static_cast<long double>(*d) * static_cast<long double>(unit_ns);
    if (std::fabs(ns) > 9.2e18L) return std::nullopt;
    return static_cast<std::int64_t>(std::llround(ns));
  }
  bool neg = false;
  if (!f.empty() && (f.front() == '-' || f.front() == '+')) {
    neg = f.front() == '-';
    f.remove_prefix(1);
  }
  const std::size_t dot = f.find('.');
  const std::string_view ip = f.substr(0, dot);
  const std::string_view fp = dot == std::string_view::npos ? std::string_view() : f.substr(dot + 1);
  if (ip.empty() && fp.empty()) return std::nullopt;
  int128 whole = 0;
  for (char c : ip) {
    if (c < '0' || c > '9') return std::nullopt;
    whole = whole * 10 + (c - '0');
    if (whole > static_cast<int128>(1) << 64) return std::nullopt;
  }
  int128 ns = whole * unit_ns;
  // The fraction, rounded half up to the nearest ns: frac_digits * unit / 10^n.
  int128 num = 0, den = 1;
  for (char c : fp) {
    if (c < '0' || c > '9') return std::nullopt;
    if (den < static_cast<int128>(1) << 90) {  // digits past ~27 decimals cannot change the ns
      num = num * 10 + (c - '0');
      den *= 10;
    }
  }
  ns += (num * unit_ns * 2 + den) / (2 * den);
  if (neg) ns = -ns;
  if (ns > std::numeric_limits<std::int64_t>::max() || ns < std::numeric_limits<std::int64_t>::min())
    return std::nullopt;
  return static_cast<std::int64_t>(ns);
}

}  // namespace mtp::tracking
