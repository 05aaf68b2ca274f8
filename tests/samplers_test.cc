// The samplers (src/render/samplers): values in [0,1), determinism, each pattern's
// stratification, the counts they round to, the independent stream's bits, and the fallback
// past a pattern's end.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include "core/error.h"
#include "render/samplers/sample_hashing.h"
#include "render/samplers/sample_stream.h"
#include "render/samplers/sampler.h"

namespace lanes {
namespace {

constexpr SamplerKind kAllKinds[] = {SamplerKind::kIndependent, SamplerKind::kStratified, SamplerKind::kMultijitter,
                                     SamplerKind::kOrthogonal,  SamplerKind::kLdsampler,  SamplerKind::kZSobol};

std::unique_ptr<Sampler> Make(SamplerKind kind, int count, int strength = 2, bool jitter = true) {
  SamplerDesc desc;
  desc.kind = kind;
  desc.sample_count = count;
  desc.strength = strength;
  desc.jitter = jitter;
  return MakeSampler(desc, SamplerFrame{40, 30});
}

PixelSample Key(uint32_t x, uint32_t y, uint32_t index, uint64_t seed = 5) {
  PixelSample s;
  s.x = x;
  s.y = y;
  s.index = index;
  s.seed = seed;
  s.pixel_hash = PixelRngState(seed, uint64_t(y) * 40 + x);
  return s;
}

/// The pixel's samples' values of dimension dim (2D draws), each with its own SampleRng.
std::vector<Vec2> Points(const Sampler& sampler, uint32_t x, uint32_t y, uint32_t dim, uint64_t seed = 5) {
  std::vector<Vec2> points;
  for (int i = 0; i < sampler.sample_count(); ++i) {
    Pcg32 rng = SampleRng(seed, uint64_t(y) * 40 + x, uint64_t(i));
    points.push_back(sampler.Get2D(Key(x, y, uint32_t(i), seed), dim, rng));
  }
  return points;
}

std::vector<float> Values(const Sampler& sampler, uint32_t x, uint32_t y, uint32_t dim) {
  std::vector<float> values;
  for (int i = 0; i < sampler.sample_count(); ++i) {
    Pcg32 rng = SampleRng(5, uint64_t(y) * 40 + x, uint64_t(i));
    values.push_back(sampler.Get1D(Key(x, y, uint32_t(i)), dim, rng));
  }
  return values;
}

/// Whether each of the nx x ny cells of [0,1)² holds exactly one point.
bool OnePerCell(const std::vector<Vec2>& points, int nx, int ny) {
  std::vector<int> counts(size_t(nx) * ny, 0);
  for (const Vec2& p : points) ++counts[size_t(int(p.y * ny)) * nx + int(p.x * nx)];
  for (int c : counts)
    if (c != 1) return false;
  return int(points.size()) == nx * ny;
}

bool OnePerStratum(const std::vector<float>& values) {
  const int n = int(values.size());
  std::vector<int> counts(n, 0);
  for (float v : values) ++counts[int(v * n)];
  for (int c : counts)
    if (c != 1) return false;
  return true;
}

/// The (0,m,2)-net property for 2^m points: every elementary interval of area 2^-m (2^a by
/// 2^(m−a) cells, for every a) holds exactly one.
bool IsZeroNet(const std::vector<Vec2>& points) {
  const int m = std::countr_zero(unsigned(points.size()));
  if ((size_t(1) << m) != points.size()) return false;
  for (int a = 0; a <= m; ++a)
    if (!OnePerCell(points, 1 << a, 1 << (m - a))) return false;
  return true;
}

TEST(Samplers, NamesRoundTrip) {
  for (SamplerKind kind : kAllKinds) EXPECT_EQ(ParseSamplerKind(SamplerKindName(kind)), kind);
  EXPECT_FALSE(ParseSamplerKind("halton").has_value());
}

TEST(Samplers, ValuesLieInTheUnitCubeAndRepeat) {
  for (SamplerKind kind : kAllKinds) {
    const std::unique_ptr<Sampler> sampler = Make(kind, 16);
    for (uint32_t dim = 0; dim < 40; ++dim)
      for (uint32_t px : {0u, 7u, 39u})
        for (int i = 0; i < sampler->sample_count() + 3; ++i) {  // a few past the pattern too
          Pcg32 a = SampleRng(9, px, uint64_t(i)), b = SampleRng(9, px, uint64_t(i));
          const PixelSample key = Key(px, 29 - px % 30, uint32_t(i), 9);
          const float u = sampler->Get1D(key, dim, a);
          const Vec2 v = sampler->Get2D(key, dim, a);
          EXPECT_TRUE(u >= 0.0f && u < 1.0f) << SamplerKindName(kind) << " " << u;
          EXPECT_TRUE(v.x >= 0.0f && v.x < 1.0f && v.y >= 0.0f && v.y < 1.0f) << SamplerKindName(kind);
          EXPECT_EQ(sampler->Get1D(key, dim, b), u) << SamplerKindName(kind);
          const Vec2 w = sampler->Get2D(key, dim, b);
          EXPECT_EQ(w.x, v.x);
          EXPECT_EQ(w.y, v.y);
        }
  }
}

TEST(Samplers, CountsRoundAsMitsubaDoes) {
  EXPECT_EQ(Make(SamplerKind::kIndependent, 10)->sample_count(), 10);
  EXPECT_EQ(Make(SamplerKind::kStratified, 10)->sample_count(), 16);
  EXPECT_EQ(Make(SamplerKind::kStratified, 16)->sample_count(), 16);
  EXPECT_EQ(Make(SamplerKind::kMultijitter, 10)->sample_count(), 12);  // 4 x 3
  EXPECT_EQ(Make(SamplerKind::kMultijitter, 16)->sample_count(), 16);
  EXPECT_EQ(Make(SamplerKind::kOrthogonal, 10)->sample_count(), 25);
  EXPECT_EQ(Make(SamplerKind::kOrthogonal, 4)->sample_count(), 4);
  EXPECT_EQ(Make(SamplerKind::kOrthogonal, 10, 3)->sample_count(), 27);
  EXPECT_EQ(Make(SamplerKind::kLdsampler, 1)->sample_count(), 4);
  EXPECT_EQ(Make(SamplerKind::kLdsampler, 17)->sample_count(), 64);
  EXPECT_EQ(Make(SamplerKind::kZSobol, 10)->sample_count(), 10);
  EXPECT_THROW(Make(SamplerKind::kOrthogonal, 10, 1), Error);
  EXPECT_THROW(Make(SamplerKind::kStratified, 0), Error);
}

TEST(Samplers, StratifiedPutsOneSamplePerStratum) {
  for (bool jitter : {true, false}) {
    const std::unique_ptr<Sampler> sampler = Make(SamplerKind::kStratified, 16, 2, jitter);
    for (uint32_t dim = 0; dim < 6; ++dim) {
      EXPECT_TRUE(OnePerCell(Points(*sampler, 3, 4, dim), 4, 4)) << dim;
      EXPECT_TRUE(OnePerStratum(Values(*sampler, 3, 4, dim))) << dim;
    }
    if (!jitter)
      for (float v : Values(*sampler, 1, 1, 2)) EXPECT_FLOAT_EQ(std::fmod(v * 16.0f, 1.0f), 0.5f);
  }
}

TEST(Samplers, MultijitterIsStratifiedIn2DAndInEachAxis) {
  for (int count : {16, 12}) {  // 4 x 4 and 4 x 3
    const std::unique_ptr<Sampler> sampler = Make(SamplerKind::kMultijitter, count);
    const int ry = count == 16 ? 4 : 3, rx = count / ry;
    for (uint32_t dim = 0; dim < 6; ++dim) {
      const std::vector<Vec2> points = Points(*sampler, 5, 2, dim);
      EXPECT_TRUE(OnePerCell(points, rx, ry)) << count << " " << dim;
      EXPECT_TRUE(OnePerCell(points, count, 1)) << count << " " << dim;  // x alone: count strata
      EXPECT_TRUE(OnePerCell(points, 1, count)) << count << " " << dim;  // y alone
      EXPECT_TRUE(OnePerStratum(Values(*sampler, 5, 2, dim)));
    }
  }
}

TEST(Samplers, OrthogonalArraysStratifyEveryPairOfColumns) {
  // Strength 2, p = 5: columns 0..5 (Bose); every pair of them is a 5 x 5 grid with one sample
  // per cell, and each alone has one sample in each of the 25 strata.
  const std::unique_ptr<Sampler> sampler = Make(SamplerKind::kOrthogonal, 25);
  std::vector<std::vector<float>> columns;
  for (uint32_t dim = 0; dim <= 5; ++dim) {
    columns.push_back(Values(*sampler, 8, 9, dim));
    EXPECT_TRUE(OnePerStratum(columns.back())) << dim;
  }
  for (size_t j = 0; j < columns.size(); ++j)
    for (size_t k = j + 1; k < columns.size(); ++k) {
      std::vector<Vec2> pair;
      for (size_t i = 0; i < columns[j].size(); ++i) pair.push_back(Vec2(columns[j][i], columns[k][i]));
      EXPECT_TRUE(OnePerCell(pair, 5, 5)) << j << "," << k;
    }
  // A 2D draw is two consecutive columns.
  EXPECT_TRUE(OnePerCell(Points(*sampler, 8, 9, 2), 5, 5));
  // Strength 3, p = 3 (Bush): any three columns of 27 samples fill the 3 x 3 x 3 cells.
  const std::unique_ptr<Sampler> bush = Make(SamplerKind::kOrthogonal, 27, 3);
  const std::vector<float> a = Values(*bush, 1, 2, 0), b = Values(*bush, 1, 2, 1), c = Values(*bush, 1, 2, 2);
  std::set<int> cells;
  for (size_t i = 0; i < a.size(); ++i) cells.insert(int(a[i] * 3) * 9 + int(b[i] * 3) * 3 + int(c[i] * 3));
  EXPECT_EQ(cells.size(), 27u);
  EXPECT_TRUE(OnePerStratum(a));
  EXPECT_TRUE(OnePerStratum(c));
}

TEST(Samplers, LdsamplerAndZSobolGiveZeroTwoNets) {
  for (int count : {4, 16, 64}) {
    const std::unique_ptr<Sampler> ld = Make(SamplerKind::kLdsampler, count);
    for (uint32_t dim = 0; dim < 8; ++dim) {
      EXPECT_TRUE(IsZeroNet(Points(*ld, 2, 3, dim))) << count << " " << dim;
      EXPECT_TRUE(OnePerStratum(Values(*ld, 2, 3, dim))) << count << " " << dim;
    }
  }
  for (int count : {1, 2, 8, 16, 32, 256}) {  // odd and even powers of two
    const std::unique_ptr<Sampler> zsobol = Make(SamplerKind::kZSobol, count);
    for (uint32_t px : {0u, 13u, 39u})
      for (uint32_t dim = 0; dim < 12; dim += 2) {
        EXPECT_TRUE(IsZeroNet(Points(*zsobol, px, 29 - px % 30, dim))) << count << " " << px << " " << dim;
        EXPECT_TRUE(OnePerStratum(Values(*zsobol, px, 29 - px % 30, dim))) << count << " " << px << " " << dim;
      }
  }
}

TEST(Samplers, ZSobolPixelsTakeDifferentPoints) {
  // One sequence serves all pixels: neighbours must not repeat each other's points.
  const std::unique_ptr<Sampler> zsobol = Make(SamplerKind::kZSobol, 4);
  std::set<std::pair<float, float>> seen;
  for (uint32_t y = 0; y < 30; ++y)
    for (uint32_t x = 0; x < 40; ++x)
      for (const Vec2& p : Points(*zsobol, x, y, 4)) seen.insert({p.x, p.y});
  EXPECT_GT(seen.size(), size_t(0.99 * 40 * 30 * 4));
}

TEST(Samplers, SeedsChangeTheValues) {
  for (SamplerKind kind : kAllKinds) {
    const std::unique_ptr<Sampler> sampler = Make(kind, 16);
    const std::vector<Vec2> a = Points(*sampler, 4, 4, 2, 1), b = Points(*sampler, 4, 4, 2, 2);
    int same = 0;
    for (size_t i = 0; i < a.size(); ++i) same += a[i].x == b[i].x && a[i].y == b[i].y;
    EXPECT_LT(same, 3) << SamplerKindName(kind);
  }
}

TEST(Samplers, PastThePatternTheSampleRngTakesOver) {
  // Mitsuba's samplers are PCG32 samplers underneath: indices past the count, and orthogonal
  // dimensions past the array's columns, are the sample's own PCG32 floats.
  const std::unique_ptr<Sampler> stratified = Make(SamplerKind::kStratified, 4);
  Pcg32 a = SampleRng(1, 2, 7), b = SampleRng(1, 2, 7);
  EXPECT_EQ(stratified->Get1D(Key(2, 0, 7), 3, a), b.NextFloat());
  const std::unique_ptr<Sampler> orthogonal = Make(SamplerKind::kOrthogonal, 4);  // p = 2: columns 0..2
  Pcg32 c = SampleRng(1, 2, 1), d = SampleRng(1, 2, 1);
  EXPECT_EQ(orthogonal->Get1D(Key(2, 0, 1), 3, c), d.NextFloat());
}

TEST(Samplers, IndependentStreamIsThePcgItWraps) {
  Pcg32 rng = SampleRng(3, 11, 2), copy = rng;
  SampleStream stream(rng);
  EXPECT_EQ(stream.Next1D(), copy.NextFloat());
  const float first = copy.NextFloat(), second = copy.NextFloat();
  const Vec2 pair = stream.Next2D();
  EXPECT_EQ(pair.y, first);  // the draw order lanes' integrators always had (sampler.h)
  EXPECT_EQ(pair.x, second);
}

TEST(Samplers, StreamWalksTheSamplersDimensions) {
  for (SamplerKind kind : {SamplerKind::kStratified, SamplerKind::kOrthogonal, SamplerKind::kZSobol}) {
    const std::unique_ptr<Sampler> sampler = Make(kind, 16);
    const PixelSample key = Key(6, 7, 3);
    SampleStream stream(*sampler, key, SampleRng(5, 7 * 40 + 6, 3), 2);
    Pcg32 rng = SampleRng(5, 7 * 40 + 6, 3);
    const float u = stream.Next1D();
    EXPECT_EQ(u, sampler->Get1D(key, 2, rng));
    const Vec2 v = stream.Next2D(), w = sampler->Get2D(key, 3, rng);
    EXPECT_EQ(v.x, w.x);
    EXPECT_EQ(v.y, w.y);
    EXPECT_EQ(stream.Next1D(), sampler->Get1D(key, 3 + sampler->dimensions_per_2d(), rng)) << SamplerKindName(kind);
  }
}

TEST(Samplers, PermuteIndexIsAPermutation) {
  for (uint32_t n = 1; n <= 70; ++n)
    for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
      std::set<uint32_t> seen;
      for (uint32_t i = 0; i < n; ++i) seen.insert(sampling::PermuteIndex(i, n, seed));
      EXPECT_EQ(seen.size(), n);
      EXPECT_LT(*seen.rbegin(), n);
    }
}

}  // namespace
}  // namespace lanes
