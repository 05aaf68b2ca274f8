// Mitsuba's hdrfilm outputs through the renderer: a film crop window gives the crop-sized
// image of the whole frame's pixels, an rgba film's alpha is the pixel's coverage, and a
// moment integrator's layers hold the moments of its samples. Checked on a plane that covers
// the right half of the image but for half a pixel column, where alpha and the variance of a
// normals render both follow from the fraction a of the column's samples that hit:
// the box-filtered normal's z is a, its second moment a, its variance a − a².
#include <gtest/gtest.h>

#include <cstring>

#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "render/integrators/moment_integrator.h"
#include "render/renderer.h"
#include "render/result_layers.h"
#include "small_cornell.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;
using testing::WriteFile;

constexpr int kSide = 16;

/// 16 x 16 pixels looking down at z = 0 from height 1 with a 90° fov: the image spans world
/// x in [−1, 1], column i at x = 2·(i + ½)/16 − 1 (camera x is lookat's left, world −x). The
/// plane starts at x = 1/16, the centre of column 8.
Scene HalfCoveredScene(const TempDir& dir, int spp) {
  WriteFile(dir.File("half.obj"), "v 0.0625 -5 0\nv 5 -5 0\nv 5 5 0\nv 0.0625 5 0\nf 1 2 3 4\n");
  WriteFile(dir.File("half.xml"),
            "<scene><integrator type=\"normals\"/><sampler type=\"independent\"><integer name=\"sampleCount\" value=\"" +
                std::to_string(spp) +
                "\"/></sampler>"
                R"(<camera type="perspective"><transform name="toWorld"><lookat origin="0,0,1" target="0,0,0" up="0,1,0"/></transform>
                   <float name="fov" value="90"/><integer name="width" value="16"/><integer name="height" value="16"/>
                   <rfilter type="box"/></camera>
                 <mesh type="obj"><string name="filename" value="half.obj"/></mesh></scene>)");
  return LoadScene(dir.File("half.xml"));
}

TEST(FilmOutput, AlphaIsCoverageAndMomentsAreThoseOfTheSamples) {
  TempDir dir;
  Scene scene = HalfCoveredScene(dir, 64);
  scene.film.pixel_format = PixelFormat::kRgba;
  scene.integrator = std::make_unique<MomentIntegrator>(std::move(scene.integrator), "nested");
  scene.BuildAccel();
  RenderOptions options;
  options.seed = 3;
  RenderResult result = Render(scene, options);
  ASSERT_EQ(result.alpha.size(), size_t(kSide * kSide));
  ASSERT_EQ(result.moment2.size(), size_t(3 * kSide * kSide));
  const std::vector<float> rgb = result.rgb, alpha = result.alpha, m2 = result.moment2;
  double half_column = 0;
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x) {
      const size_t p = size_t(y) * kSide + x;
      const float a = alpha[p];
      if (x < 8) {
        EXPECT_EQ(a, 0.0f) << x << "," << y;
      } else if (x > 8) {
        EXPECT_EQ(a, 1.0f) << x << "," << y;
      } else {
        half_column += a;
      }
      // normals' B is |n_z| = 1 on the plane, 0 off it: the hit fraction again.
      EXPECT_NEAR(rgb[3 * p + 2], a, 1e-6f) << x << "," << y;
      EXPECT_NEAR(m2[3 * p + 2], a, 1e-6f) << x << "," << y;
    }
  // Column 8's 16 pixels hold 1024 samples, half of which hit (σ of the mean: 1/64).
  EXPECT_NEAR(half_column / kSide, 0.5, 0.07);

  // The EXR: alpha as A, Mitsuba's moment layers, lanes' variance.
  const std::vector<ImageLayer> layers = TakeResultLayers(&result, AovRequest{});
  const std::string path = dir.File("out.exr");
  WriteExr(path, RgbImage{kSide, kSide, result.rgb}, layers);
  const ExrImage exr = ReadExrImage(path);
  std::vector<std::string> names;
  for (const ImageLayer& l : exr.layers) names.push_back(l.name);
  // OpenEXR keeps channels sorted by name.
  EXPECT_EQ(names, (std::vector<std::string>{"", "m2_nested", "nested", "var_nested"}));
  int w = 0, h = 0;
  const std::vector<float> file_alpha = ReadExrChannel(path, "A", &w, &h);
  const std::vector<float> mean = ReadExrChannel(path, "nested.B", &w, &h);
  const std::vector<float> second = ReadExrChannel(path, "m2_nested.B", &w, &h);
  const std::vector<float> variance = ReadExrChannel(path, "var_nested.B", &w, &h);
  for (size_t p = 0; p < alpha.size(); ++p) {
    EXPECT_EQ(file_alpha[p], alpha[p]);
    EXPECT_EQ(mean[p], rgb[3 * p + 2]);
    EXPECT_EQ(second[p], m2[3 * p + 2]);
    EXPECT_NEAR(variance[p], alpha[p] * (1 - alpha[p]), 1e-5f) << p;
  }
}

/// Column means of an alpha image.
std::vector<double> ColumnMeans(const std::vector<float>& alpha) {
  std::vector<double> out(kSide, 0.0);
  for (size_t p = 0; p < alpha.size(); ++p) out[p % kSide] += alpha[p] / kSide;
  return out;
}

TEST(FilmOutput, ThinLensKeepsThePlaneInFocusSharpAndBlursItOutOfFocus) {
  TempDir dir;
  Scene scene = HalfCoveredScene(dir, 64);
  scene.film.pixel_format = PixelFormat::kRgba;
  scene.BuildAccel();
  CameraDesc d;
  d.kind = CameraKind::kThinLens;
  d.width = d.height = kSide;
  d.fov = 90.0f;
  d.aperture_radius = 0.2f;
  Matrix4 look;
  ASSERT_TRUE(LookAtMatrix({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, &look));
  ASSERT_TRUE(Transform::FromMatrix(look, &d.to_world));
  RenderOptions options;
  options.seed = 8;
  // Focused on the plane, every lens ray of a film position meets it where the pinhole ray
  // does: the coverage is the pinhole's, whole columns 0 or 1 but the edge's.
  d.focus_distance = 1.0f;
  scene.camera = Camera::FromDesc(d);
  const std::vector<double> sharp = ColumnMeans(Render(scene, options).alpha);
  EXPECT_EQ(sharp[7], 0.0);
  EXPECT_EQ(sharp[9], 1.0);
  EXPECT_NEAR(sharp[8], 0.5, 0.07);
  // Focused at 0.5, a point of the plane spreads over a disk of radius 0.2 (1.6 pixels): the
  // edge's neighbours are partly covered, and the mean coverage stays a half.
  d.focus_distance = 0.5f;
  scene.camera = Camera::FromDesc(d);
  const std::vector<double> blurred = ColumnMeans(Render(scene, options).alpha);
  EXPECT_GT(blurred[7], 0.02);
  EXPECT_LT(blurred[9], 0.98);
  EXPECT_EQ(blurred[4], 0.0);
  EXPECT_EQ(blurred[12], 1.0);
  double mean = 0;
  for (double c : blurred) mean += c / kSide;
  EXPECT_NEAR(mean, 7.5 / 16, 0.01);  // columns 9 to 15 and half of 8, as in focus
}

TEST(FilmOutput, FilmCropIsTheFullFramesPixels) {
  TempDir dir;
  Scene scene = LoadScene(testing::WriteSmallCornell(dir.path(), "path_mis"));
  scene.film.pixel_format = PixelFormat::kRgba;
  scene.BuildAccel();
  RenderOptions options;
  options.seed = 5;
  const RenderResult full = Render(scene, options);
  // Off the tile grid, reaching the frame's right edge.
  scene.film.crop_offset_x = 41;
  scene.film.crop_offset_y = 17;
  scene.film.crop_width = testing::kSmallCornellWidth - 41;
  scene.film.crop_height = 30;
  const RenderResult crop = Render(scene, options);
  EXPECT_EQ(crop.window, (PixelWindow{41, 17, testing::kSmallCornellWidth, 47}));
  ASSERT_EQ(crop.rgb.size(), size_t(3) * crop.window.width() * crop.window.height());
  ASSERT_EQ(crop.alpha.size(), size_t(crop.window.width()) * crop.window.height());
  int differing = 0;
  for (int y = 0; y < crop.window.height(); ++y)
    for (int x = 0; x < crop.window.width(); ++x) {
      const size_t c = size_t(y) * crop.window.width() + x;
      const size_t f = size_t(y + 17) * testing::kSmallCornellWidth + (x + 41);
      differing += std::memcmp(&crop.rgb[3 * c], &full.rgb[3 * f], 3 * sizeof(float)) != 0;
      differing += crop.alpha[c] != full.alpha[f];
    }
  EXPECT_EQ(differing, 0);
  // RenderOptions::crop wins over the film's; a film crop outside the frame is an error.
  options.crop = PixelWindow{0, 0, 8, 8};
  EXPECT_EQ(Render(scene, options).window, options.crop);
  options.crop = PixelWindow{};
  scene.film.crop_width = testing::kSmallCornellWidth;
  EXPECT_NE(testing::ErrorMessage([&] { Render(scene, options); }).find("does not lie in the"), std::string::npos);
}

}  // namespace
}  // namespace lanes
