// Line-by-line reader for text files that may be gzip-compressed (CARMEN logs are usually
// shipped as .log.gz). zlib's gz* interface reads gzip members and plain files alike, so the
// caller never needs to know which one it has.
//
// Lines are returned without their terminator ("\n" or "\r\n") and may be arbitrarily long.
// Every failure is a core::DataError naming the file and, where one applies, the line:
// "cannot open" (missing, unreadable or a directory), corrupt or truncated gzip data, and a NUL
// byte inside a line (binary data in a text file). Built on gzread with its own line splitting
// rather than gzgets, because gzgets cannot report a NUL inside a line and costs a copy per line.
// One instance is not thread-safe; separate instances are.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace omnilrf::experiments::io {

class LineReader {
 public:
  // Opens `path`; throws core::DataError(path, 0, "cannot open: <reason>").
  explicit LineReader(std::string path);
  // Reads `contents` (plain text, copied) as if it were the file `name`: errors name `name`.
  // For text that is already in memory (fuzzing, tests, standard input).
  LineReader(std::string name, std::string_view contents);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Reads the next line into `*line` (valid until the next call). Returns false at end of file.
  bool Next(std::string_view* line);

  // 1-based number of the line last returned by Next (0 before the first call).
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

  // Throws core::DataError(path(), line_number(), problem).
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  // Refills buffer_; returns false at end of file, throws on a read error.
  bool Fill();
  // Counts the line, strips a trailing '\r', rejects NUL bytes and hands `text` out.
  bool Emit(std::string_view text, std::string_view* line);

  std::string path_;
  void* file_ = nullptr;  // gzFile; kept opaque so <zlib.h> stays out of this header.
  std::vector<char> buffer_;
  size_t begin_ = 0;  // first unread byte of buffer_
  size_t end_ = 0;    // one past the last valid byte of buffer_
  bool eof_ = false;
  std::string carry_;  // a line that crosses a buffer boundary
  int line_number_ = 0;
};

// Splits `line` at runs of spaces and tabs into `*fields` (cleared first); the views point into
// `line`. Leading and trailing blanks produce no empty fields.
void SplitFields(std::string_view line, std::vector<std::string_view>* fields);

// Parses the whole of `text` as a decimal or scientific double (std::from_chars, locale-free; a
// leading '+' is accepted). Returns false unless every character is consumed. "nan" and "inf"
// parse, so callers that need a finite value check std::isfinite themselves.
bool ParseDouble(std::string_view text, double* value);

// The shortest text ParseDouble reads back to exactly `value` (std::to_chars; -0 is written 0).
std::string ShortestNumber(double value);

// Parses the whole of `text` as a base-10 integer (leading '+' accepted).
bool ParseInt64(std::string_view text, long long* value);

}  // namespace omnilrf::experiments::io
