// The vectorised film splat (ImageBlock::PutBatch), camera rays (GenerateRays) and camera
// samples (GenerateCameraSamples) against their scalar references (Put, GenerateRay, the
// SampleRng loop), bit for bit, on every SIMD target this machine runs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/image_block.h"
#include "simd/camera_samples.h"
#include "simd/simd_targets.h"
#include "tests/simd_target_param.h"

namespace lanes {
namespace {

uint32_t Bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

using BatchPerTarget = testing::SimdTargetTest;

/// Samples over the tile, its border and beyond: uniform, on pixel centres and edges (where
/// footprints are widest and weights hit the table's end), a few non-finite radiances, then
/// runs of samples in one pixel.
void MakeSamples(int x0, int y0, int w, int h, float radius, uint32_t seed, std::vector<Vec2>* pos,
                 std::vector<Vec3>* rad) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float reach = radius + 1.5f;
  for (int i = 0; i < 3000; ++i) {
    float x, y;
    switch (i % 4) {
      case 0:  // inside the tile
        x = x0 + u(gen) * w;
        y = y0 + u(gen) * h;
        break;
      case 1:  // anywhere the footprint can touch the stored block, and a little beyond
        x = x0 - reach + u(gen) * (w + 2 * reach);
        y = y0 - reach + u(gen) * (h + 2 * reach);
        break;
      case 2:  // pixel centres and edges
        x = x0 + std::floor(u(gen) * w) + 0.5f * float(i / 4 % 3);
        y = y0 + std::floor(u(gen) * h) + 0.5f * float(i / 12 % 3);
        break;
      default: {  // across the tile's edges and corners
        const float ex = i / 4 % 2 ? float(x0) : float(x0 + w), ey = i / 8 % 2 ? float(y0) : float(y0 + h);
        x = i / 16 % 2 ? ex + (u(gen) - 0.5f) * 2 * radius : x0 + u(gen) * w;
        y = ey + (u(gen) - 0.5f) * 2 * radius;
        break;
      }
    }
    pos->push_back(Vec2(x, y));
    rad->push_back(Vec3(u(gen) * 4 - 1, u(gen), u(gen) * 1e3f));
  }
  (*rad)[17] = Vec3(std::numeric_limits<float>::infinity(), 0, 1);
  (*rad)[1234] = Vec3(0, std::numeric_limits<float>::quiet_NaN(), -0.0f);
  // Far off, where the kernel's integer conversions stop being exact: they land nowhere.
  for (const Vec2 far : {Vec2(1e7f, float(y0)), Vec2(float(x0), -3e6f), Vec2(0x1p21f + 0.5f, 0x1p22f),
                         Vec2(-0x1p21f, float(y0)), Vec2(std::numeric_limits<float>::infinity(), 1.0f)}) {
    pos->push_back(far);
    rad->push_back(Vec3(1, 2, 3));
  }
  // Runs of samples in one pixel, as the renderer passes them (the splat keeps such a run's
  // pixels in registers): pixels over the tile and its border, some runs with their offsets
  // on the pixel's edges, one with a non-finite colour in its middle.
  std::uniform_int_distribution<int> run_length(1, 40);
  for (int run = 0; run < 120; ++run) {
    const int px = x0 - 2 + int(u(gen) * float(w + 4)), py = y0 - 2 + int(u(gen) * float(h + 4));
    const int length = run_length(gen);
    for (int k = 0; k < length; ++k) {
      const bool on_edges = run % 3 == 0;
      const float ox = on_edges ? 0.5f * float(k % 2) : u(gen), oy = on_edges ? 0.5f * float(k / 2 % 2) : u(gen);
      pos->push_back(Vec2(float(px) + ox, float(py) + oy));
      rad->push_back(run == 7 && k == length / 2 ? Vec3(1, -std::numeric_limits<float>::infinity(), 0)
                                                 : Vec3(u(gen) * 4 - 1, u(gen), u(gen) * 1e3f));
    }
  }
}

TEST_P(BatchPerTarget, PutBatchMatchesPutForEveryFilter) {
  const ReconstructionFilter filters[] = {
      ReconstructionFilter::Gaussian(), ReconstructionFilter::Gaussian(7.0f, 2.0f),
      ReconstructionFilter::Gaussian(0.7f, 0.3f), ReconstructionFilter::Gaussian(3.3f, 1.0f),
      ReconstructionFilter::Box(), ReconstructionFilter::Tent(), ReconstructionFilter::Mitchell(),
      ReconstructionFilter::Mitchell(5.0f), ReconstructionFilter::Gaussian(9.5f, 3.0f),
      // Every side of the block a run of samples adds to in registers (2 to 8 pixels).
      ReconstructionFilter::Gaussian(1.5f, 0.4f), ReconstructionFilter::Gaussian(2.5f, 0.7f),
      ReconstructionFilter::Mitchell(3.5f),
      // Mitsuba's: lanczos' negative lobes, radii for box and tent, the 4-sigma gaussian.
      ReconstructionFilter::Lanczos(), ReconstructionFilter::Lanczos(2), ReconstructionFilter::Lanczos(7),
      ReconstructionFilter::Box(1.5f), ReconstructionFilter::Tent(2.5f), ReconstructionFilter::MitsubaGaussian()};
  struct Tile { int x0, y0, w, h; };
  // A full tile, a ragged edge tile (stored width not a multiple of 4) and a 1-pixel tile.
  const Tile tiles[] = {{64, 32, 32, 32}, {736, 96, 31, 13}, {5, 7, 1, 1}};
  for (const ReconstructionFilter& f : filters) {
    for (const Tile& t : tiles) {
      std::vector<Vec2> pos;
      std::vector<Vec3> rad;
      MakeSamples(t.x0, t.y0, t.w, t.h, f.radius(), 7u + t.w, &pos, &rad);
      ImageBlock scalar(t.x0, t.y0, t.w, t.h, f), batch(t.x0, t.y0, t.w, t.h, f);
      for (size_t i = 0; i < pos.size(); ++i) scalar.Put(pos[i], rad[i]);
      // Uneven batches, as the renderer's last batch can be.
      for (size_t i = 0; i < pos.size(); i += 1000) {
        const size_t n = std::min<size_t>(1000, pos.size() - i) - (i == 0 ? 1 : 0);
        batch.PutBatch(std::span(pos).subspan(i, n), std::span(rad).subspan(i, n));
        if (i == 0) batch.PutBatch(std::span(pos).subspan(n, 1), std::span(rad).subspan(n, 1));
      }
      int touched = 0;
      for (int y = 0; y < scalar.stored_height(); ++y)
        for (int x = 0; x < scalar.stored_width(); ++x)
          for (int c = 0; c < 4; ++c) {
            const float a = scalar.Pixel(x, y)[c], b = batch.Pixel(x, y)[c];
            touched += a != 0;
            if (std::isnan(a) && std::isnan(b)) continue;
            ASSERT_EQ(Bits(a), Bits(b)) << f.name() << " r=" << f.radius() << " tile " << t.x0 << ","
                                        << t.y0 << " pixel " << x << "," << y << " channel " << c
                                        << ": " << a << " vs " << b;
          }
      EXPECT_GT(touched, 0) << f.name();
    }
  }
}

TEST_P(BatchPerTarget, CameraSamplesMatchTheScalarLoop) {
  for (uint64_t seed : {uint64_t(0), uint64_t(12345), ~uint64_t(0)}) {
    for (size_t count : {size_t(1), size_t(3), size_t(8), size_t(9), size_t(32), size_t(33)}) {
      const uint64_t first_sample = count == 33 ? 1000 : 0;
      std::vector<uint64_t> mix, state, index;
      std::vector<float> xs, ys;
      for (size_t s = 0; s < count; ++s) mix.push_back(SampleStreamMix(first_sample + s));
      // Pixels at the image's corners and far into a huge image.
      for (uint64_t pixel : {uint64_t(0), uint64_t(767), uint64_t(589823), (uint64_t(1) << 40) + 7}) {
        state.push_back(PixelRngState(seed, pixel));
        index.push_back(pixel);
        xs.push_back(float(pixel % 768));
        ys.push_back(float(pixel / 768 % 4096));
      }
      CameraSampleRequest q;
      q.pixel_state = state.data();
      q.pixel_index = index.data();
      q.x = xs.data();
      q.y = ys.data();
      q.pixels = state.size();
      q.sample_mix = mix.data();
      q.count = count;
      std::vector<Vec2> positions(q.pixels * count, Vec2(-1.0f, -1.0f));
      std::vector<Pcg32> rngs(q.pixels * count, Pcg32(0, 0));
      GenerateCameraSamples(q, positions.data(), rngs.data());
      for (size_t p = 0; p < q.pixels; ++p) {
        for (size_t s = 0; s < count; ++s) {
          Pcg32 want = SampleRng(seed, index[p], first_sample + s);
          const float ox = want.NextFloat(), oy = want.NextFloat();
          const Vec2 got = positions[p * count + s];
          ASSERT_EQ(Bits(got.x), Bits(xs[p] + ox)) << "pixel " << index[p] << " sample " << s;
          ASSERT_EQ(Bits(got.y), Bits(ys[p] + oy)) << "pixel " << index[p] << " sample " << s;
          Pcg32 rng = rngs[p * count + s];
          for (int k = 0; k < 4; ++k) ASSERT_EQ(rng.NextU32(), want.NextU32()) << "sample " << s << " draw " << k;
        }
      }
    }
  }
}

void ExpectSameRays(const PerspectiveCamera& cam, const std::vector<Vec2>& samples, const char* what) {
  RayBatch rays;
  rays.Resize(samples.size() + 3);
  cam.GenerateRays(samples, &rays, 3);
  for (size_t i = 0; i < samples.size(); ++i) {
    const Ray a = cam.GenerateRay(samples[i]), b = rays.Get(3 + i);
    const float ref[] = {a.origin.x, a.origin.y, a.origin.z, a.direction.x, a.direction.y,
                         a.direction.z, a.tnear, a.tfar};
    const float got[] = {b.origin.x, b.origin.y, b.origin.z, b.direction.x, b.direction.y,
                         b.direction.z, b.tnear, b.tfar};
    for (int k = 0; k < 8; ++k)
      ASSERT_EQ(Bits(ref[k]), Bits(got[k])) << what << " sample " << i << " (" << samples[i].x << ", "
                                            << samples[i].y << ") component " << k;
  }
}

TEST_P(BatchPerTarget, GenerateRaysMatchesGenerateRayBitForBit) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Matrix4 look;
  ASSERT_TRUE(LookAtMatrix({0.3f, 4.0f, -2.0f}, {0.1f, 0.2f, 0.3f}, {0.2f, 1, 0}, &look));
  Transform rigid, stretched;
  ASSERT_TRUE(Transform::FromMatrix(look, &rigid));
  ASSERT_TRUE(Transform::FromMatrix(look * ScaleMatrix({1.5f, -0.7f, 2.0f}), &stretched));
  const PerspectiveCamera cameras[] = {
      PerspectiveCamera(768, 768, 40.0f, 1e-4f, 1e4f, rigid),
      PerspectiveCamera(1280, 720, 90.0f, 0.5f, 100.0f, Transform()),
      PerspectiveCamera(33, 517, 12.5f, 1e-3f, 1e3f, stretched),
      // Mitsuba's principal point offsets, which the kernel adds as the scalar path does.
      PerspectiveCamera(640, 480, 55.0f, 1e-2f, 1e4f, rigid, Vec2(0.125f, -0.3f)),
      PerspectiveCamera(99, 101, 20.0f, 1e-2f, 1e4f, stretched, Vec2(-0.01f, 0.07f))};
  for (const PerspectiveCamera& cam : cameras) {
    // Odd counts exercise the kernel's tail; corners and centres the exact values.
    for (size_t count : {size_t(1), size_t(7), size_t(4099)}) {
      std::vector<Vec2> samples;
      for (size_t i = 0; i < count; ++i)
        samples.push_back(Vec2(u(gen) * cam.width(), u(gen) * cam.height()));
      samples[0] = Vec2(0, 0);
      if (count > 2) samples[1] = Vec2(float(cam.width()), float(cam.height()));
      if (count > 3) samples[2] = Vec2(0.5f * cam.width(), 0.5f * cam.height());
      ExpectSameRays(cam, samples, GetParam().c_str());
    }
  }
}

LANES_INSTANTIATE_PER_SIMD_TARGET(BatchPerTarget);

}  // namespace
}  // namespace lanes
