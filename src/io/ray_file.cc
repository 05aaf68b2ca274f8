#include "io/ray_file.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>

#include "core/atomic_file.h"
#include "core/error.h"

namespace lanes {
namespace {

constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 32;
constexpr size_t kRayRecordBytes = 32;
constexpr size_t kHitRecordBytes = 8;
// 2^28 rays is 8 GiB of records: far beyond any image-sized set, and small enough that a
// corrupt count in a huge file is refused before we try to allocate it.
constexpr uint64_t kMaxRecords = uint64_t(1) << 28;

constexpr std::pair<RayKind, const char*> kKindNames[] = {
    {RayKind::kPrimary, "primary"}, {RayKind::kShadow, "shadow"}, {RayKind::kDiffuse, "diffuse"}};

// Byte-wise encoding keeps the files little endian whatever the host is.
void PutU32(uint32_t v, unsigned char* p) {
  p[0] = (unsigned char)(v);
  p[1] = (unsigned char)(v >> 8);
  p[2] = (unsigned char)(v >> 16);
  p[3] = (unsigned char)(v >> 24);
}
uint32_t GetU32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void PutF32(float f, unsigned char* p) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(v, p);
}
float GetF32(const unsigned char* p) {
  const uint32_t v = GetU32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

struct Header {
  RayKind kind;
  uint32_t count, width, height;
};

void EncodeHeader(const char magic[4], const Header& h, unsigned char* out) {
  std::memcpy(out, magic, 4);
  PutU32(kVersion, out + 4);
  PutU32(uint32_t(h.kind), out + 8);
  PutU32(h.count, out + 12);
  PutU32(h.width, out + 16);
  PutU32(h.height, out + 20);
  PutU32(0, out + 24);
  PutU32(0, out + 28);
}

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw Error(SourceLocation{path}, message);
}

/// Writes header + count records (encode(i, record) fills one) via a temporary file.
template <typename Encode>
void WriteRecords(const std::string& path, const char magic[4], const Header& header,
                  size_t record_bytes, Encode&& encode) {
  LANES_CHECK((header.width == 0 && header.height == 0) ||
              uint64_t(header.width) * header.height == header.count);
  WriteFileAtomically(path, [&](std::ostream& out) {
    unsigned char head[kHeaderBytes];
    EncodeHeader(magic, header, head);
    out.write(reinterpret_cast<const char*>(head), kHeaderBytes);
    // Encoded in chunks: a record-at-a-time write is slow, a whole-file buffer wasteful.
    constexpr size_t kChunkRecords = 4096;
    std::vector<unsigned char> chunk(kChunkRecords * record_bytes);
    for (size_t begin = 0; begin < header.count && out; begin += kChunkRecords) {
      const size_t end = std::min<size_t>(header.count, begin + kChunkRecords);
      for (size_t i = begin; i < end; ++i) encode(i, &chunk[(i - begin) * record_bytes]);
      out.write(reinterpret_cast<const char*>(chunk.data()), std::streamsize((end - begin) * record_bytes));
    }
    return bool(out);
  });
}

/// Checks a file's 32-byte header against `magic` and its total size `file_bytes` (so a
/// corrupt count is refused before the records are read or allocated).
Header CheckHeader(const std::string& path, const char magic[4], const char* what, size_t record_bytes,
                   const unsigned char* head, uint64_t file_bytes) {
  if (std::memcmp(head, magic, 4) != 0)
    Fail(path, std::string("not a ") + what + " (magic is not \"" + std::string(magic, 4) + "\")");
  const uint32_t version = GetU32(head + 4);
  if (version != kVersion)
    Fail(path, "unsupported " + std::string(what) + " version " + std::to_string(version) +
                   " (this build reads version 1)");
  const uint32_t kind = GetU32(head + 8);
  if (kind > uint32_t(RayKind::kDiffuse))
    Fail(path, "unknown ray kind " + std::to_string(kind) + " (0 primary, 1 shadow, 2 diffuse)");
  Header header;
  header.kind = RayKind(kind);
  header.count = GetU32(head + 12);
  header.width = GetU32(head + 16);
  header.height = GetU32(head + 20);
  if (GetU32(head + 24) != 0 || GetU32(head + 28) != 0) Fail(path, "reserved header fields are not zero");
  if ((header.width != 0 || header.height != 0) &&
      uint64_t(header.width) * header.height != header.count)
    Fail(path, "header says " + std::to_string(header.width) + " x " + std::to_string(header.height) +
                   " but holds " + std::to_string(header.count) + " records");
  if (header.count > kMaxRecords)
    Fail(path, "header claims " + std::to_string(header.count) + " records, more than the " +
                   std::to_string(kMaxRecords) + " this reader accepts");
  const uint64_t expected = kHeaderBytes + uint64_t(header.count) * record_bytes;
  if (file_bytes < expected)
    Fail(path, "truncated " + std::string(what) + ": header says " + std::to_string(header.count) +
                   " records (" + std::to_string(expected) + " bytes) but the file has " +
                   std::to_string(file_bytes) + " bytes");
  if (file_bytes > expected)
    Fail(path, std::to_string(file_bytes - expected) + " bytes after the last of the " +
                   std::to_string(header.count) + " records the header announces");
  return header;
}

[[noreturn]] void FailShort(const std::string& path, const char* what, uint64_t file_bytes) {
  Fail(path, "truncated " + std::string(what) + ": " + std::to_string(file_bytes) +
                 " bytes, shorter than the 32-byte header");
}

/// Reads and checks the header of `path` and returns the record bytes that follow.
std::vector<unsigned char> ReadRecords(const std::string& path, const char magic[4],
                                       const char* what, size_t record_bytes, Header* header) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) Fail(path, "is a directory, not a " + std::string(what));
  // A FIFO or device would block the open or never end; only regular files hold ray sets.
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    Fail(path, "is not a regular file (" + std::string(what) + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open ") + what + ": " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(0, std::ios::beg);
  if (end < 0) Fail(path, std::string("cannot read ") + what);
  const uint64_t file_bytes = uint64_t(end);
  if (file_bytes < kHeaderBytes) FailShort(path, what, file_bytes);
  unsigned char head[kHeaderBytes];
  if (!in.read(reinterpret_cast<char*>(head), kHeaderBytes)) Fail(path, std::string("cannot read ") + what);
  *header = CheckHeader(path, magic, what, record_bytes, head, file_bytes);
  std::vector<unsigned char> records(file_bytes - kHeaderBytes);
  if (!in.read(reinterpret_cast<char*>(records.data()), std::streamsize(records.size())))
    Fail(path, std::string("cannot read ") + what);
  return records;
}

/// The in-memory form of ReadRecords: checks the header of `bytes` and returns the records.
std::span<const unsigned char> ParseRecords(std::span<const unsigned char> bytes, const std::string& path,
                                            const char magic[4], const char* what, size_t record_bytes,
                                            Header* header) {
  if (bytes.size() < kHeaderBytes) FailShort(path, what, bytes.size());
  *header = CheckHeader(path, magic, what, record_bytes, bytes.data(), bytes.size());
  return bytes.subspan(kHeaderBytes);
}

RayFile DecodeRayRecords(const Header& h, std::span<const unsigned char> bytes) {
  RayFile file;
  file.kind = h.kind;
  file.width = h.width;
  file.height = h.height;
  RayBatch& r = file.rays;
  r.Resize(h.count);
  float* const fields[8] = {r.ox.data(), r.oy.data(), r.oz.data(), r.dx.data(),
                            r.dy.data(), r.dz.data(), r.tnear.data(), r.tfar.data()};
  for (size_t i = 0; i < h.count; ++i) {
    const unsigned char* p = &bytes[i * kRayRecordBytes];
    for (int k = 0; k < 8; ++k) fields[k][i] = GetF32(p + 4 * k);
  }
  return file;
}

HitFile DecodeHitRecords(const Header& h, std::span<const unsigned char> bytes) {
  HitFile file;
  file.kind = h.kind;
  file.width = h.width;
  file.height = h.height;
  file.t.resize(h.count);
  file.prim.resize(h.count);
  for (size_t i = 0; i < h.count; ++i) {
    file.t[i] = GetF32(&bytes[i * kHitRecordBytes]);
    file.prim[i] = GetU32(&bytes[i * kHitRecordBytes + 4]);
  }
  return file;
}

}  // namespace

bool ParseRayKind(const std::string& name, RayKind* out) {
  for (const auto& [kind, n] : kKindNames)
    if (name == n) {
      *out = kind;
      return true;
    }
  return false;
}

const char* RayKindName(RayKind kind) {
  for (const auto& [k, n] : kKindNames)
    if (k == kind) return n;
  return "?";
}

void WriteRayFile(const std::string& path, const RayFile& file) {
  const RayBatch& r = file.rays;
  const size_t n = r.size();
  LANES_CHECK(n <= kMaxRecords);
  for (const auto* a : {&r.oy, &r.oz, &r.dx, &r.dy, &r.dz, &r.tnear, &r.tfar}) LANES_CHECK(a->size() == n);
  WriteRecords(path, "RAYS", Header{file.kind, uint32_t(n), file.width, file.height}, kRayRecordBytes,
               [&r](size_t i, unsigned char* p) {
                 const float v[8] = {r.ox[i], r.oy[i], r.oz[i], r.dx[i], r.dy[i], r.dz[i], r.tnear[i], r.tfar[i]};
                 for (int k = 0; k < 8; ++k) PutF32(v[k], p + 4 * k);
               });
}

void WriteHitFile(const std::string& path, const HitFile& file) {
  const size_t n = file.t.size();
  LANES_CHECK(n <= kMaxRecords && file.prim.size() == n);
  WriteRecords(path, "HITS", Header{file.kind, uint32_t(n), file.width, file.height}, kHitRecordBytes,
               [&file](size_t i, unsigned char* p) {
                 PutF32(file.t[i], p);
                 PutU32(file.prim[i], p + 4);
               });
}

RayFile ReadRayFile(const std::string& path) {
  Header h;
  const std::vector<unsigned char> bytes = ReadRecords(path, "RAYS", "ray file", kRayRecordBytes, &h);
  return DecodeRayRecords(h, bytes);
}

HitFile ReadHitFile(const std::string& path) {
  Header h;
  const std::vector<unsigned char> bytes = ReadRecords(path, "HITS", "hit file", kHitRecordBytes, &h);
  return DecodeHitRecords(h, bytes);
}

RayFile ParseRayFile(std::span<const unsigned char> bytes, const std::string& path) {
  Header h;
  const auto records = ParseRecords(bytes, path, "RAYS", "ray file", kRayRecordBytes, &h);
  return DecodeRayRecords(h, records);
}

HitFile ParseHitFile(std::span<const unsigned char> bytes, const std::string& path) {
  Header h;
  const auto records = ParseRecords(bytes, path, "HITS", "hit file", kHitRecordBytes, &h);
  return DecodeHitRecords(h, records);
}

}  // namespace lanes
