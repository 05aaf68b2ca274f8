#pragma once
// The sRGB transfer function (IEC 61966-2-1), for images and for mesh colours that files store
// sRGB-encoded (8- and 16-bit PNGs, integer PLY colour properties).

namespace lanes {

/// The sRGB encoding of a linear value in [0, 1].
float LinearToSrgb(float v);
/// Its inverse: the linear value of an sRGB-encoded value in [0, 1] (values below the toe,
/// negative ones included, scale linearly).
float SrgbToLinear(float v);

}  // namespace lanes
