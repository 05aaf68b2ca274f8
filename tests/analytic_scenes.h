#pragma once
// Scenes with known answers for the integrator tests: squares, a downward camera, and the
// quadrature that turns a per-point answer into the mean over the camera's image.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/vec.h"
#include "harness/statistics.h"
#include "test_util.h"

namespace lanes::testing {

inline constexpr double kPiD = 3.14159265358979323846;

/// A square of half-size `half` at height z, facing +z (up) or -z (down), as OBJ text.
inline std::string Square(double half, double z, bool up) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "v %g %g %g\nv %g %g %g\nv %g %g %g\nv %g %g %g\n%s\n", -half, -half, z, half, -half, z,
                half, half, z, -half, half, z, up ? "f 1 2 3 4" : "f 4 3 2 1");
  return buf;
}

/// Camera looking straight down -z from height `z`, square image, fov in degrees.
inline std::string DownCamera(double z, double fov) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                R"(<camera type="perspective"><transform name="toWorld"><lookat origin="0,0,%g" target="0,0,0" up="0,1,0"/></transform>
                   <float name="fov" value="%g"/><integer name="width" value="16"/><integer name="height" value="16"/></camera>)",
                z, fov);
  return buf;
}

/// Where the camera ray of image sample (u, v) in [0,1]² meets the plane z = 0 (camera at
/// height h looking down, lookat up = +y): Nori's mapping ((1−2u)/c, (1−2v)/c, 1) in camera
/// space, camera x = lookat's left = cross(up, dir) = cross(y, −z) = −x.
inline void PlanePoint(double u, double v, double h, double fov, double* x, double* y) {
  const double c = 1.0 / std::tan(0.5 * fov * kPiD / 180.0);
  *x = -(1 - 2 * u) / c * h;
  *y = (1 - 2 * v) / c * h;
}

/// Mean over the image of f(hit point on z = 0), by midpoint quadrature.
template <typename F>
double ImageMean(double h, double fov, F f) {
  const int n = 600;
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x, y;
      PlanePoint((i + 0.5) / n, (j + 0.5) / n, h, fov, &x, &y);
      sum += f(x, y);
    }
  return sum / (double(n) * n);
}

/// Unoccluded fraction (1/π)∫V cos θ dω at ground point (x, y) under a square of half-size a
/// at height h: 1 − F, with the point-to-polygon form factor from Lambert's formula
/// F = (1/2π) Σ_edges θ_i (n · (r_i × r_{i+1}) / |r_i × r_{i+1}|).
inline double UnoccludedAo(double x, double y, double a, double h) {
  const double cx[4] = {-a, a, a, -a}, cy[4] = {-a, -a, a, a};
  double f = 0;
  for (int i = 0; i < 4; ++i) {
    const int k = (i + 1) % 4;
    const double r0[3] = {cx[i] - x, cy[i] - y, h}, r1[3] = {cx[k] - x, cy[k] - y, h};
    const double cr[3] = {r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2], r0[0] * r1[1] - r0[1] * r1[0]};
    const double l0 = std::sqrt(r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2]);
    const double l1 = std::sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
    const double angle = std::acos((r0[0] * r1[0] + r0[1] * r1[1] + r0[2] * r1[2]) / (l0 * l1));
    const double lc = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    f += angle * cr[2] / lc;  // n = +z
  }
  return 1.0 - std::fabs(f) / (2 * kPiD);
}

/// Luminance of each pixel of an RGB image minus its expected value, as running statistics.
inline RunningStats LuminanceResiduals(const std::vector<float>& rgb, const std::vector<double>& expected) {
  RunningStats residual;
  for (size_t p = 0; p < expected.size(); ++p)
    residual.Add(Luminance(Vec3(rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2])) - expected[p]);
  return residual;
}

/// Nori's integrator element of the given type.
inline std::string IntegratorElement(const std::string& type) { return "<integrator type=\"" + type + "\"/>"; }

/// A diffuse ground under a square area light, seen from straight above; its answer is
/// Lambert's form factor (UnoccludedAo), its meshes ground.obj and light.obj.
struct AreaLightScene {
  double a = 0.5, h = 0.6, radiance = 2.0, albedo = 0.7;
  double camera_height = 0.3, fov = 90;

  std::string Body(const std::string& integrator) const {
    char buf[1024];
    std::snprintf(buf, sizeof buf, R"(
        <mesh type="obj"><string name="filename" value="ground.obj"/>
          <bsdf type="diffuse"><color name="albedo" value="%g,%g,%g"/></bsdf></mesh>
        <mesh type="obj"><string name="filename" value="light.obj"/>
          <bsdf type="diffuse"><color name="albedo" value="0,0,0"/></bsdf>
          <emitter type="area"><color name="radiance" value="%g,%g,%g"/></emitter></mesh>)",
                  albedo, albedo, albedo, radiance, radiance, radiance);
    return IntegratorElement(integrator) + DownCamera(camera_height, fov) + buf;
  }
  /// Body at side x side pixels with a box filter, so each pixel is the mean of its own samples.
  std::string BoxFilteredBody(const std::string& integrator, int side) const {
    std::string body = Body(integrator);
    body.replace(body.find("</camera>"), 9, R"(<rfilter type="box"/></camera>)");
    for (const char* name : {"width", "height"}) {
      const std::string from = std::string("name=\"") + name + "\" value=\"16\"";
      body.replace(body.find(from), from.size(), std::string("name=\"") + name + "\" value=\"" + std::to_string(side) + "\"");
    }
    return body;
  }
  /// Each pixel's expected value in BoxFilteredBody's side x side image (quadrature over the
  /// pixel), row-major. The scene is symmetric under x → −x and y → −y, so the image's
  /// orientation does not matter.
  std::vector<double> PixelMeans(int side) const {
    std::vector<double> expected(size_t(side) * side);
    const int q = 6;
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        double sum = 0;
        for (int b = 0; b < q; ++b)
          for (int c = 0; c < q; ++c) {
            double x, y;
            PlanePoint((i + (c + 0.5) / q) / side, (j + (b + 0.5) / q) / side, camera_height, fov, &x, &y);
            sum += albedo * radiance * (1.0 - UnoccludedAo(x, y, a, h));
          }
        expected[size_t(j) * side + i] = sum / (q * q);
      }
    return expected;
  }
  void Write(const TempDir& dir) const {
    WriteFile(dir.File("ground.obj"), Square(100, 0, true));
    WriteFile(dir.File("light.obj"), Square(a, h, false));
  }
  double Reference() const {
    return ImageMean(camera_height, fov, [&](double x, double y) {
      return albedo * radiance * (1.0 - UnoccludedAo(x, y, a, h));
    });
  }
};

}  // namespace lanes::testing
