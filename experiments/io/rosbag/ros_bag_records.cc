#include "experiments/io/rosbag/ros_bag_records.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace omnilrf::experiments::io::ros_bag_messages {
namespace {

constexpr char kVersionLine[] = "#ROSBAG V2.0\n";
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 31;

enum Op : unsigned char {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

[[noreturn]] void Fail(std::uint64_t at, const std::string& problem) {
  throw std::runtime_error("record at byte " + std::to_string(at) + ": " + problem);
}

std::uint32_t U32(const char* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);  // bags are little-endian, as every machine omnilrf builds for
  return v;
}

using Fields = std::map<std::string, std::string>;

Fields ParseHeader(const char* p, std::uint32_t length, std::uint64_t at, const char* what) {
  Fields fields;
  std::uint32_t k = 0;
  while (k < length) {
    if (length - k < 4) Fail(at, std::string(what) + ": a field length is cut short");
    const std::uint32_t n = U32(p + k);
    k += 4;
    if (n > length - k) {
      Fail(at, std::string(what) + ": a field of " + std::to_string(n) + " bytes runs past its " +
                   std::to_string(length) + "-byte header");
    }
    const char* field = p + k;
    const void* eq = std::memchr(field, '=', n);
    if (eq == nullptr || eq == field) Fail(at, std::string(what) + ": a field is not name=value");
    const char* value = static_cast<const char*>(eq) + 1;
    fields[std::string(field, static_cast<const char*>(eq))] = std::string(value, field + n);
    k += n;
  }
  return fields;
}

const std::string& Field(const Fields& fields, const char* name, size_t bytes, std::uint64_t at) {
  const auto it = fields.find(name);
  if (it == fields.end()) Fail(at, std::string("the header has no '") + name + "' field");
  if (bytes != 0 && it->second.size() != bytes) {
    Fail(at, std::string("header field '") + name + "' has " + std::to_string(it->second.size()) +
                 " bytes, not " + std::to_string(bytes));
  }
  return it->second;
}

unsigned char OpOf(const Fields& fields, std::uint64_t at) {
  return static_cast<unsigned char>(Field(fields, "op", 1, at)[0]);
}

std::vector<char> Decompress(const std::string& compression, std::vector<char>& data,
                             std::uint32_t size, std::uint64_t at) {
  if (size > kMaxChunkBytes) Fail(at, "chunk claims " + std::to_string(size) + " bytes");
  std::vector<char> out(size);
  unsigned int got = size;
  if (compression == "none") {
    if (data.size() != size) Fail(at, "uncompressed chunk size differs from its data length");
    return std::move(data);
  } else if (compression == "bz2") {
    if (BZ2_bzBuffToBuffDecompress(out.data(), &got, data.data(),
                                   static_cast<unsigned int>(data.size()), 0, 0) != BZ_OK) {
      Fail(at, "bz2 chunk does not decompress (corrupt or cut short)");
    }
  } else if (compression == "lz4") {
    if (roslz4_buffToBuffDecompress(data.data(), static_cast<unsigned int>(data.size()), out.data(),
                                    &got) != ROSLZ4_OK) {
      Fail(at, "lz4 chunk does not decompress (corrupt or cut short)");
    }
  } else {
    Fail(at, "unknown chunk compression '" + compression + "' (a bag has none, bz2 or lz4)");
  }
  if (got != size)
    Fail(at,
         "chunk decompresses to " + std::to_string(got) + " bytes, not " + std::to_string(size));
  return out;
}

// The records inside a decompressed chunk (message data and connections); their offsets.
std::set<std::uint32_t> CheckChunkRecords(const std::vector<char>& chunk, std::uint64_t at) {
  std::set<std::uint32_t> starts;
  const std::uint64_t n = chunk.size();
  std::uint64_t k = 0;
  while (k < n) {
    starts.insert(static_cast<std::uint32_t>(k));
    if (n - k < 4) Fail(at, "a record inside the chunk is cut short");
    const std::uint32_t header = U32(chunk.data() + k);
    if (header > n - k - 4) Fail(at, "a record header inside the chunk runs past the chunk");
    const Fields fields = ParseHeader(chunk.data() + k + 4, header, at, "a record in the chunk");
    const std::uint64_t data_at = k + 4 + header;
    if (n - data_at < 4) Fail(at, "a record inside the chunk has no data length");
    const std::uint32_t data = U32(chunk.data() + data_at);
    if (data > n - data_at - 4) Fail(at, "a record's data inside the chunk runs past the chunk");
    const unsigned char op = OpOf(fields, at);
    if (op == kConnection) {
      (void)ParseHeader(chunk.data() + data_at + 4, data, at, "a connection in the chunk");
    } else if (op != kMessageData) {
      Fail(at, "a chunk holds a record of op " + std::to_string(op));
    }
    k = data_at + 4 + data;
  }
  return starts;
}

}  // namespace

void CheckBagRecords(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // rosbag_storage says why it cannot open it
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  char version[sizeof kVersionLine - 1] = {};
  if (!in.read(version, sizeof version) ||
      std::memcmp(version, kVersionLine, sizeof version) != 0) {
    throw std::runtime_error("not a ROS bag v2.0 file (its first line is not #ROSBAG V2.0)");
  }
  std::uint64_t at = sizeof version;
  std::set<std::uint64_t> records, chunks;
  std::map<std::uint64_t, std::set<std::uint32_t>> chunk_records;  // chunk → record offsets
  std::vector<std::uint64_t> chunk_refs;
  std::uint64_t index_pos = 0, last_chunk = 0;
  bool have_chunk = false;
  std::vector<char> buffer;
  auto read = [&](std::uint64_t from, std::uint64_t bytes, const char* what) {
    if (bytes > size - from)
      Fail(at, std::string(what) + " runs past the end of the file (cut short)");
    buffer.resize(bytes);
    in.seekg(static_cast<std::streamoff>(from));
    if (!in.read(buffer.data(), static_cast<std::streamsize>(bytes))) Fail(at, "cannot read");
  };
  while (at < size) {
    records.insert(at);
    read(at, 4, "the header length");
    const std::uint32_t header = U32(buffer.data());
    read(at + 4, header, "the header");
    const Fields fields = ParseHeader(buffer.data(), header, at, "the record header");
    const std::uint64_t data_at = at + 4 + header;
    read(data_at, 4, "the data length");
    const std::uint32_t data = U32(buffer.data());
    if (data > size - data_at - 4) Fail(at, "the data runs past the end of the file (cut short)");
    const unsigned char op = OpOf(fields, at);
    switch (op) {
      case kBagHeader: {
        std::memcpy(&index_pos, Field(fields, "index_pos", 8, at).data(), 8);
        break;
      }
      case kChunk: {
        const std::string compression = Field(fields, "compression", 0, at);
        const std::uint32_t unpacked = U32(Field(fields, "size", 4, at).data());
        read(data_at + 4, data, "the chunk");
        chunk_records[at] = CheckChunkRecords(Decompress(compression, buffer, unpacked, at), at);
        chunks.insert(at);
        last_chunk = at;
        have_chunk = true;
        break;
      }
      case kIndexData: {
        if (U32(Field(fields, "ver", 4, at).data()) != 1) Fail(at, "index data version is not 1");
        const std::uint32_t count = U32(Field(fields, "count", 4, at).data());
        if (std::uint64_t{count} * 12 != data) Fail(at, "index data length is not count x 12");
        if (!have_chunk) Fail(at, "index data before any chunk");
        read(data_at + 4, data, "the index");
        const std::set<std::uint32_t>& starts = chunk_records[last_chunk];
        for (std::uint32_t e = 0; e < count; ++e) {
          if (starts.count(U32(buffer.data() + 12 * e + 8)) == 0) {
            Fail(at, "index entry " + std::to_string(e) + " points into no record of its chunk");
          }
        }
        break;
      }
      case kChunkInfo: {
        std::uint64_t chunk_pos = 0;
        std::memcpy(&chunk_pos, Field(fields, "chunk_pos", 8, at).data(), 8);
        const std::uint32_t count = U32(Field(fields, "count", 4, at).data());
        if (std::uint64_t{count} * 8 != data) Fail(at, "chunk info length is not count x 8");
        chunk_refs.push_back(chunk_pos);
        break;
      }
      case kConnection: {
        read(data_at + 4, data, "the connection");
        (void)ParseHeader(buffer.data(), data, at, "the connection header");
        break;
      }
      case kMessageData:
        break;
      default:
        Fail(at, "unknown record op " + std::to_string(op));
    }
    at = data_at + 4 + data;
  }
  if (index_pos != 0 && records.count(index_pos) == 0) {
    throw std::runtime_error("the bag header's index_pos " + std::to_string(index_pos) +
                             " is the start of no record (a cut-short or corrupt bag)");
  }
  for (const std::uint64_t c : chunk_refs) {
    if (chunks.count(c) == 0) {
      throw std::runtime_error("a chunk info names chunk_pos " + std::to_string(c) +
                               ", which is the start of no chunk");
    }
  }
}

}  // namespace omnilrf::experiments::io::ros_bag_messages
