// .rays and .hits files: exact round trips, and every way a file can be wrong is refused with
// an Error that names the file (before anything large is allocated).
#include "io/ray_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;

constexpr float kInf = std::numeric_limits<float>::infinity();

RayFile SampleRays() {
  RayFile f;
  f.kind = RayKind::kDiffuse;
  f.width = 3;
  f.height = 2;
  f.rays.Resize(6);
  for (size_t i = 0; i < 6; ++i)
    f.rays.Set(i, Ray{{float(i), -1.5f, 1e-30f}, {0.25f, -0.0f, 1.0f}, 1e-4f * float(i), i == 3 ? 0.0f : kInf});
  f.rays.tnear[3] = 1.0f;  // an invalid record survives as written
  return f;
}

using testing::ReadFile;

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

void PutU32(std::string* bytes, size_t offset, uint32_t v) {
  for (int k = 0; k < 4; ++k) (*bytes)[offset + k] = char((v >> (8 * k)) & 0xff);
}

/// Expects reading `path` as a ray file to throw an Error naming the file and containing `what`.
void ExpectRayFileError(const std::string& path, const std::string& what) {
  try {
    ReadRayFile(path);
    ADD_FAILURE() << "no error for " << what;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(RayFile, RaysRoundTripBitExactly) {
  TempDir dir;
  const RayFile in = SampleRays();
  WriteRayFile(dir.File("a.rays"), in);
  const RayFile out = ReadRayFile(dir.File("a.rays"));
  EXPECT_EQ(out.kind, RayKind::kDiffuse);
  EXPECT_EQ(out.width, 3u);
  EXPECT_EQ(out.height, 2u);
  ASSERT_EQ(out.rays.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    const Ray a = in.rays.Get(i), b = out.rays.Get(i);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << i;  // -0.0f and 1e-30f too
  }
  EXPECT_EQ(ReadFile(dir.File("a.rays")).size(), 32u + 6 * 32);
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(RayFile, HeaderIsLittleEndianAsSpecified) {
  TempDir dir;
  WriteRayFile(dir.File("a.rays"), SampleRays());
  const std::string b = ReadFile(dir.File("a.rays"));
  ASSERT_GE(b.size(), 36u);
  EXPECT_EQ(b.substr(0, 4), "RAYS");
  const unsigned char expected[28] = {1, 0, 0, 0, 2, 0, 0, 0, 6, 0, 0, 0, 3, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(std::memcmp(b.data() + 4, expected, 28), 0);
  // Record 1 starts with ox = 1.0f = 0x3f800000.
  const unsigned char one[4] = {0x00, 0x00, 0x80, 0x3f};
  EXPECT_EQ(std::memcmp(b.data() + 64, one, 4), 0);
}

TEST(RayFile, HitsRoundTrip) {
  TempDir dir;
  HitFile in;
  in.kind = RayKind::kShadow;
  in.t = {kInf, 0.5f, 3.25f};
  in.prim = {0u, 1u, 0xFFFFFFFFu};
  WriteHitFile(dir.File("a.hits"), in);
  EXPECT_EQ(ReadFile(dir.File("a.hits")).substr(0, 4), "HITS");
  EXPECT_EQ(ReadFile(dir.File("a.hits")).size(), 32u + 3 * 8);
  const HitFile out = ReadHitFile(dir.File("a.hits"));
  EXPECT_EQ(out.kind, RayKind::kShadow);
  EXPECT_EQ(out.width, 0u);
  EXPECT_EQ(out.t, in.t);
  EXPECT_EQ(out.prim, in.prim);
}

TEST(RayFile, EmptySetRoundTrips) {
  TempDir dir;
  RayFile in;
  WriteRayFile(dir.File("e.rays"), in);
  EXPECT_EQ(ReadRayFile(dir.File("e.rays")).rays.size(), 0u);
}

TEST(RayFile, KindNames) {
  RayKind k = RayKind::kPrimary;
  EXPECT_TRUE(ParseRayKind("shadow", &k));
  EXPECT_EQ(k, RayKind::kShadow);
  EXPECT_STREQ(RayKindName(RayKind::kDiffuse), "diffuse");
  EXPECT_FALSE(ParseRayKind("Shadow", &k));
  EXPECT_EQ(k, RayKind::kShadow);
}

TEST(RayFile, RejectsMissingFileAndDirectory) {
  TempDir dir;
  ExpectRayFileError(dir.File("missing.rays"), "cannot open");
  ExpectRayFileError(dir.path().string(), "directory");
}

TEST(RayFile, RejectsEveryCorruption) {
  TempDir dir;
  WriteRayFile(dir.File("good.rays"), SampleRays());
  const std::string good = ReadFile(dir.File("good.rays"));
  const std::string bad = dir.File("bad.rays");
  auto with = [&](size_t offset, uint32_t value) {
    std::string b = good;
    PutU32(&b, offset, value);
    WriteBytes(bad, b);
  };

  WriteBytes(bad, "");
  ExpectRayFileError(bad, "truncated");
  WriteBytes(bad, good.substr(0, 31));
  ExpectRayFileError(bad, "truncated");
  WriteBytes(bad, "HITS" + good.substr(4));
  ExpectRayFileError(bad, "magic");
  WriteBytes(bad, "rays" + good.substr(4));
  ExpectRayFileError(bad, "magic");
  with(4, 2);
  ExpectRayFileError(bad, "version 2");
  with(4, 0);
  ExpectRayFileError(bad, "version 0");
  with(8, 3);
  ExpectRayFileError(bad, "kind 3");
  with(24, 1);
  ExpectRayFileError(bad, "reserved");
  with(28, 0x80000000u);
  ExpectRayFileError(bad, "reserved");
  with(16, 4);  // 4 x 2 != 6 records
  ExpectRayFileError(bad, "4 x 2");
  // A record short, a byte short, a byte too many.
  WriteBytes(bad, good.substr(0, good.size() - 32));
  ExpectRayFileError(bad, "truncated");
  WriteBytes(bad, good.substr(0, good.size() - 1));
  ExpectRayFileError(bad, "truncated");
  WriteBytes(bad, good + "x");
  ExpectRayFileError(bad, "after the last");
  // A count that disagrees with the size, in both directions (layout cleared to 0 x 0 so
  // only the size check can catch it).
  {
    std::string b = good;
    PutU32(&b, 16, 0);
    PutU32(&b, 20, 0);
    PutU32(&b, 12, 7);
    WriteBytes(bad, b);
    ExpectRayFileError(bad, "truncated");
    PutU32(&b, 12, 5);
    WriteBytes(bad, b);
    ExpectRayFileError(bad, "after the last");
  }
}

TEST(RayFile, AbsurdCountsAreRefusedWithoutAllocating) {
  TempDir dir;
  WriteRayFile(dir.File("good.rays"), SampleRays());
  std::string b = ReadFile(dir.File("good.rays"));
  PutU32(&b, 16, 0);
  PutU32(&b, 20, 0);
  // 2^32 - 1 records would be 128 GiB: refused by the cap, not by a failed allocation.
  PutU32(&b, 12, 0xFFFFFFFFu);
  WriteBytes(dir.File("huge.rays"), b);
  ExpectRayFileError(dir.File("huge.rays"), "more than");
  // Just under the cap but far more than the file holds: refused by the size check.
  PutU32(&b, 12, 1u << 27);
  WriteBytes(dir.File("big.rays"), b);
  ExpectRayFileError(dir.File("big.rays"), "truncated");
  // The same as a 65536 x 65536 layout: the product overflows 32 bits but not the check.
  PutU32(&b, 12, 0);
  PutU32(&b, 16, 65536);
  PutU32(&b, 20, 65536);
  WriteBytes(dir.File("wide.rays"), b);
  ExpectRayFileError(dir.File("wide.rays"), "65536 x 65536");
}

TEST(RayFile, HitFileChecksItsOwnMagicAndSize) {
  TempDir dir;
  WriteRayFile(dir.File("a.rays"), SampleRays());
  EXPECT_THROW(ReadHitFile(dir.File("a.rays")), Error);
  HitFile h;
  h.t = {1.0f, 2.0f};
  h.prim = {3u, 4u};
  WriteHitFile(dir.File("a.hits"), h);
  EXPECT_THROW(ReadRayFile(dir.File("a.hits")), Error);
  std::string b = ReadFile(dir.File("a.hits"));
  WriteBytes(dir.File("t.hits"), b.substr(0, b.size() - 4));
  try {
    ReadHitFile(dir.File("t.hits"));
    ADD_FAILURE() << "truncated hit file accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.File("t.hits")), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(RayFile, WriteFailureNamesTheFileAndLeavesNothing) {
  TempDir dir;
  const std::string path = dir.File("no/such/dir/a.rays");
  try {
    WriteRayFile(path, SampleRays());
    ADD_FAILURE() << "write into a missing directory succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  // A failed rewrite keeps the old file whole.
  WriteRayFile(dir.File("keep.rays"), SampleRays());
  std::filesystem::create_directory(dir.File("blocker.rays"));
  EXPECT_THROW(WriteRayFile(dir.File("blocker.rays"), SampleRays()), Error);
  EXPECT_EQ(ReadRayFile(dir.File("keep.rays")).rays.size(), 6u);
}

}  // namespace
}  // namespace lanes
