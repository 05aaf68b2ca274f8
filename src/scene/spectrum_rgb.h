#pragma once
// Spectra reduced to linear sRGB, for scenes written for spectral renderers and read in RGB.

#include <span>

#include "core/vec.h"

namespace lanes {

/// One sample of a piecewise-linear spectrum.
struct SpectrumSample {
  double wavelength_nm;
  double value;
};

/// The linear sRGB (D65 white, Rec. 709 primaries) colour of a piecewise-linear spectrum,
/// zero outside its samples' range: XYZ = ∫ S(λ)·(x̄, ȳ, z̄)(λ) dλ / ∫ ȳ(λ) dλ over 360-830 nm
/// with the CIE 1931 observer, then the XYZ-to-sRGB matrix. The observer is Wyman, Sloan and
/// Shirley's multi-lobe fit (JCGT 2(2), 2013), within a few percent of the tables. samples must
/// be sorted by wavelength (at least one; a single sample is a constant spectrum).
Vec3 SpectrumToLinearSrgb(std::span<const SpectrumSample> samples);

}  // namespace lanes
