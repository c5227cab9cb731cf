// SPDX-License-Identifier: MIT
//! @file
//! Small, fast CSV plumbing for the command-line tools (not part of the library): a
//! chunked line reader, field trimming, number parsing that accepts nan/inf,
//! and a buffered writer that prints doubles so that they round-trip.
//!
//! Speed matters because a replay of 10^6 samples should take well under a
//! second: no iostreams, one fread/fwrite per MiB, std::from_chars and
//! std::to_chars for the numbers (no locale, no allocation).
#pragma once

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace csv {

//! `text` without leading and trailing spaces, tabs and carriage returns (\r\n line ends).
[[nodiscard]] inline std::string_view trim(std::string_view text) noexcept {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

//! Why a text is not a number (parse_number()).
enum class NumberError {
  kNone = 0,     ///< parsed
  kEmpty,        ///< nothing to parse
  kNotANumber,   ///< not the whole text is a decimal number ("1.5x", "0x1p-2", " 0.5", "1,5")
  kOutOfRange,   ///< a decimal number beyond the range of double ("1e400"); a tiny one rounds, as strtod does
};

//! What `error` says, for messages: "is not a number", "is out of the range of double".
[[nodiscard]] inline const char* to_string(NumberError error) noexcept {
  switch (error) {
    case NumberError::kNone: return "is a number";
    case NumberError::kEmpty: return "is empty";
    case NumberError::kNotANumber: return "is not a number";
    case NumberError::kOutOfRange: return "is out of the range of double";
  }
  return "is not a number";
}

//! The one number parser of every tool (CSV fields after trim(), option values as given):
//! the WHOLE text must be a decimal or exponent number with an optional sign, or nan, inf,
//! infinity in any case. No spaces, no hexadecimal, no locale. A number beyond the range of
//! double is an error (kOutOfRange), never a silent inf; one below the smallest subnormal
//! rounds (to 0 or a subnormal), as strtod does.
[[nodiscard]] inline NumberError parse_number(std::string_view text, double& value) {
  // from_chars takes no leading '+'; strtod does, so accept it too (but not "+-1" or "++1").
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return NumberError::kEmpty;
  const char* const end = text.data() + text.size();
  double parsed = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, parsed, std::chars_format::general);
  if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range)) return NumberError::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `parsed` untouched then; strtod says which way (the text is a plain
    // decimal number here, so strtod reads all of it): +-inf is overflow, anything else rounds.
    const double rounded = std::strtod(std::string(text).c_str(), nullptr);
    if (std::isinf(rounded)) return NumberError::kOutOfRange;
    parsed = rounded;
  }
  value = parsed;
  return NumberError::kNone;
}

//! parse_number() of the trimmed field: true when it is a number.
[[nodiscard]] inline bool parse_double(std::string_view text, double& value) {
  return parse_number(trim(text), value) == NumberError::kNone;
}

//! `text` for an error message: quoted, control bytes and NUL as \xNN (so that a message is
//! never cut short), a backslash and a quote escaped, and cut after 40 bytes with the length
//! said ("\"1000...\" (10000001 bytes)").
[[nodiscard]] inline std::string printable(std::string_view text) {
  constexpr std::size_t kShown = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size() && i < kShown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\\' || c == '"') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7F) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
    } else {
      out += static_cast<char>(c);
    }
  }
  out += '"';
  if (text.size() > kShown) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

//! Reads a file line by line through one reused buffer (1 MiB at a time).
class LineReader {
 public:
  explicit LineReader(std::FILE* file, std::size_t chunk_bytes = std::size_t{1} << 20)
      : file_(file), buffer_(chunk_bytes) {}

  //! The next line without its '\n' (a '\r' stays: trim() removes it).
  //! The view is valid until the next call. False at the end of the input.
  [[nodiscard]] bool next(std::string_view& line) {
    for (;;) {
      const char* const begin = buffer_.data() + begin_;
      if (const void* newline = std::memchr(begin, '\n', end_ - begin_)) {
        const auto length = static_cast<std::size_t>(static_cast<const char*>(newline) - begin);
        line = std::string_view(begin, length);
        begin_ += length + 1;
        return true;
      }
      if (at_eof_) {  // the last line may lack its '\n'
        if (begin_ == end_) return false;
        line = std::string_view(begin, end_ - begin_);
        begin_ = end_;
        return true;
      }
      refill();
    }
  }

  //! True when reading failed (as opposed to reaching the end), e.g. the input is a directory.
  [[nodiscard]] bool failed() const { return std::ferror(file_) != 0; }

  //! Why reading failed ("Is a directory"), when failed().
  [[nodiscard]] const char* error() const { return std::strerror(errno_ != 0 ? errno_ : EIO); }

 private:
  //! Moves the unfinished line to the front (growing the buffer if that line
  //! fills it) and appends the next chunk of the file.
  void refill() {
    const std::size_t rest = end_ - begin_;
    std::memmove(buffer_.data(), buffer_.data() + begin_, rest);
    begin_ = 0;
    end_ = rest;
    if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
    errno = 0;
    const std::size_t count = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_);
    if (count == 0 && std::ferror(file_) != 0) errno_ = errno;
    end_ += count;
    at_eof_ = count == 0;
  }

  std::FILE* file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;  // first unread byte
  std::size_t end_ = 0;    // one past the last byte read
  bool at_eof_ = false;
  int errno_ = 0;  // of the failed read
};

//! Writes CSV rows through a 1 MiB buffer. Fields are separated by commas;
//! end_row() terminates a row. The buffer always keeps room for one row of
//! up to 64 numeric fields, so field() never checks for space.
class Writer {
 public:
  explicit Writer(std::FILE* file) : file_(file), buffer_(kCapacity) {}
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() { flush(); }  // also keeps the rows written before an error

  //! Raw text, e.g. a header row (include the '\n' yourself).
  void text(std::string_view text) {
    if (text.size() > kCapacity - size_) flush();
    if (text.size() > kCapacity) {
      ok_ = ok_ && std::fwrite(text.data(), 1, text.size(), file_) == text.size();
      return;
    }
    std::memcpy(buffer_.data() + size_, text.data(), text.size());
    size_ += text.size();
    if (size_ > kCapacity - kRowBytes) flush();
  }

  //! A double with printf("%.17g") semantics: it reads back bit-identical.
  //! Any NaN prints as "nan" (to_chars would print "-nan" for a negative one).
  void field(double value) {
    separator();
    if (std::isnan(value)) {
      text("nan");
      return;
    }
    char* const first = buffer_.data() + size_;
    const auto result = std::to_chars(first, first + kFieldBytes, value, std::chars_format::general, 17);
    size_ += static_cast<std::size_t>(result.ptr - first);
  }

  //! An unsigned integer (bit masks, flags, enum values).
  void field(std::uint32_t value) {
    separator();
    char* const first = buffer_.data() + size_;
    const auto result = std::to_chars(first, first + kFieldBytes, value);
    size_ += static_cast<std::size_t>(result.ptr - first);
  }

  void end_row() {
    buffer_[size_++] = '\n';
    row_started_ = false;
    if (size_ > kCapacity - kRowBytes) flush();
  }

  //! Writes the buffer out; false if any write so far failed.
  bool flush() {
    if (size_ > 0) ok_ = ok_ && std::fwrite(buffer_.data(), 1, size_, file_) == size_;
    size_ = 0;
    return ok_ && std::fflush(file_) == 0;
  }

 private:
  static constexpr std::size_t kCapacity = std::size_t{1} << 20;
  static constexpr std::size_t kFieldBytes = 32;              // "-1.2345678901234567e-308" is 24
  static constexpr std::size_t kRowBytes = 64 * kFieldBytes;  // room kept for one more row

  void separator() {
    if (row_started_) buffer_[size_++] = ',';
    row_started_ = true;
  }

  std::FILE* file_;
  std::vector<char> buffer_;
  std::size_t size_ = 0;
  bool row_started_ = false;
  bool ok_ = true;
};

}  // namespace csv
