#include "scene/spectrum_rgb.h"

#include <cmath>

namespace lanes {
namespace {

// A lobe of the fit: a Gaussian with different widths below and above its centre.
double Lobe(double lambda, double mean, double sigma_below, double sigma_above) {
  const double t = (lambda - mean) / (lambda < mean ? sigma_below : sigma_above);
  return std::exp(-0.5 * t * t);
}

// Wyman, Sloan and Shirley 2013, equation 2 and table 1 (the multi-lobe fit).
void ColorMatching(double l, double* x, double* y, double* z) {
  *x = 1.056 * Lobe(l, 599.8, 37.9, 31.0) + 0.362 * Lobe(l, 442.0, 16.0, 26.7) -
       0.065 * Lobe(l, 501.1, 20.4, 26.2);
  *y = 0.821 * Lobe(l, 568.8, 46.9, 40.5) + 0.286 * Lobe(l, 530.9, 16.3, 31.1);
  *z = 1.217 * Lobe(l, 437.0, 11.8, 36.0) + 0.681 * Lobe(l, 459.0, 26.0, 13.8);
}

double ValueAt(std::span<const SpectrumSample> s, double lambda) {
  if (s.size() == 1) return s[0].value;
  if (lambda < s.front().wavelength_nm || lambda > s.back().wavelength_nm) return 0;
  size_t i = 1;
  while (i + 1 < s.size() && s[i].wavelength_nm < lambda) ++i;
  const double w0 = s[i - 1].wavelength_nm, w1 = s[i].wavelength_nm;
  const double t = w1 > w0 ? (lambda - w0) / (w1 - w0) : 0;
  return s[i - 1].value * (1 - t) + s[i].value * t;
}

}  // namespace

Vec3 SpectrumToLinearSrgb(std::span<const SpectrumSample> samples) {
  double X = 0, Y = 0, Z = 0, y_integral = 0;
  // 1 nm steps: the fit's narrowest lobe is 11.8 nm wide, so the sum is converged.
  for (double l = 360.5; l < 830; l += 1) {
    double x, y, z;
    ColorMatching(l, &x, &y, &z);
    const double v = ValueAt(samples, l);
    X += v * x;
    Y += v * y;
    Z += v * z;
    y_integral += y;
  }
  X /= y_integral;
  Y /= y_integral;
  Z /= y_integral;
  // IEC 61966-2-1 (sRGB) XYZ-to-linear-RGB matrix.
  return Vec3(float(3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z),
              float(-0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z),
              float(0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z));
}

}  // namespace lanes
