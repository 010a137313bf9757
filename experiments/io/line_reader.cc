#include "experiments/io/line_reader.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <utility>

#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr size_t kBufferBytes = size_t{1} << 18;

gzFile AsGz(void* file) { return static_cast<gzFile>(file); }

// gzerror's message starts with "<path>: ", which the DataError already names.
std::string GzMessage(const std::string& path, const char* message) {
  std::string text = message != nullptr ? message : "unknown error";
  if (text.rfind(path + ": ", 0) == 0) text.erase(0, path.size() + 2);
  return text;
}

}  // namespace

LineReader::LineReader(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) {
    throw core::DataError(path_, 0, "cannot open: is a directory");
  }
  errno = 0;
  gzFile file = gzopen(path_.c_str(), "rb");
  if (file == nullptr) {
    const int error = errno;
    throw core::DataError(
        path_, 0,
        std::string("cannot open: ") + (error != 0 ? std::strerror(error) : "out of memory"));
  }
  file_ = file;
  // Small files get small buffers (a fuzzer opens thousands per second); a big or compressed
  // one gets kBufferBytes. Lines longer than the buffer are carried across refills anyway.
  const std::uintmax_t bytes = std::filesystem::file_size(path_, ec);
  const size_t size =
      ec ? kBufferBytes
         : static_cast<size_t>(std::clamp<std::uintmax_t>(bytes + 1, 4096, kBufferBytes));
  gzbuffer(file, static_cast<unsigned>(size));
  buffer_.resize(size);
}

LineReader::LineReader(std::string name, std::string_view contents)
    : path_(std::move(name)), buffer_(contents.begin(), contents.end()), end_(contents.size()) {
  eof_ = true;  // everything is in buffer_ already: Fill() has nothing more to give
}

LineReader::~LineReader() {
  if (file_ != nullptr) gzclose(AsGz(file_));
}

void LineReader::Fail(const std::string& problem) const {
  throw core::DataError(path_, line_number_, problem);
}

bool LineReader::Fill() {
  if (eof_) return false;
  const int got = gzread(AsGz(file_), buffer_.data(), static_cast<unsigned>(buffer_.size()));
  if (got < 0) {
    int code = Z_OK;
    const char* message = gzerror(AsGz(file_), &code);
    const std::string reason = code == Z_ERRNO ? std::strerror(errno) : GzMessage(path_, message);
    // The line being read when the data broke is the one after the last complete line.
    throw core::DataError(path_, line_number_ + 1, "cannot read (corrupt gzip data?): " + reason);
  }
  begin_ = 0;
  end_ = static_cast<size_t>(got);
  if (got == 0) {
    // gzread reports a truncated gzip stream as end of file; gzerror tells the difference.
    int code = Z_OK;
    const char* message = gzerror(AsGz(file_), &code);
    if (code != Z_OK) {
      throw core::DataError(path_, line_number_ + 1,
                            "cannot read (truncated gzip data?): " + GzMessage(path_, message));
    }
    eof_ = true;
    return false;
  }
  return true;
}

bool LineReader::Next(std::string_view* line) {
  carry_.clear();
  bool carrying = false;
  for (;;) {
    if (begin_ == end_ && !Fill()) {
      if (!carrying) return false;
      break;  // last line without a terminator
    }
    const char* start = buffer_.data() + begin_;
    const size_t available = end_ - begin_;
    const void* newline = std::memchr(start, '\n', available);
    if (newline == nullptr) {
      carry_.append(start, available);
      carrying = true;
      begin_ = end_;
      continue;
    }
    const size_t length = static_cast<size_t>(static_cast<const char*>(newline) - start);
    begin_ += length + 1;
    if (carrying) {
      carry_.append(start, length);
      break;
    }
    return Emit(std::string_view(start, length), line);
  }
  return Emit(carry_, line);
}

bool LineReader::Emit(std::string_view text, std::string_view* line) {
  ++line_number_;
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  if (std::memchr(text.data(), '\0', text.size()) != nullptr) Fail("NUL byte in a text line");
  *line = text;
  return true;
}

void SplitFields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  const char* p = line.data();
  const char* const end = p + line.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    const char* start = p;
    while (p < end && *p != ' ' && *p != '\t') ++p;
    if (p > start) fields->emplace_back(start, static_cast<size_t>(p - start));
  }
}

namespace {
std::string_view StripPlus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}
}  // namespace

std::string ShortestNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value + 0.0);
  return std::string(buffer, result.ptr);
}

bool ParseDouble(std::string_view text, double* value) {
  text = StripPlus(text);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && !text.empty();
}

bool ParseInt64(std::string_view text, long long* value) {
  text = StripPlus(text);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && !text.empty();
}

}  // namespace omnilrf::experiments::io
