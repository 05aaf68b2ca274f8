#pragma once
// Image files: EXR (linear float RGB, through OpenEXR) and PNG (8-bit sRGB, through libpng).

#include <span>
#include <string>
#include <vector>

namespace lanes {

/// Extra channels written beside R, G, B in an EXR (render passes for denoisers): channel
/// names are "<name>.<channel>", values interleaved per pixel like rgb.
struct ImageLayer {
  std::string name;                   ///< e.g. "albedo"
  std::vector<std::string> channels;  ///< e.g. {"R", "G", "B"} or {"Z"}
  std::vector<float> values;          ///< channels.size() floats per pixel
};

/// A float RGB image, row-major, top row first.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;
};

/// Writes R, G, B (and every layer) as 32-bit float channels. Throws Error on failure.
void WriteExr(const std::string& path, const RgbImage& image, std::span<const ImageLayer> layers = {});
/// Reads R, G, B (missing channels read as 0). Throws Error on failure.
RgbImage ReadExr(const std::string& path);
/// Reads one float channel by its full name (e.g. "albedo.R"), width × height values, row-major.
/// Throws Error if the file cannot be read or has no such channel.
std::vector<float> ReadExrChannel(const std::string& path, const std::string& channel, int* width, int* height);
/// Writes an 8-bit sRGB PNG: each linear value clamped to [0, 1], encoded with the sRGB curve.
void WritePng(const std::string& path, const RgbImage& image);
/// Reads a PNG (any bit depth or colour type; alpha is dropped) and decodes its 8-bit sRGB
/// values to linear RGB. Throws Error naming the file when it cannot be read or decoded.
RgbImage ReadPng(const std::string& path);
/// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
float LinearToSrgb(float v);
/// Its inverse: the linear value of an sRGB-encoded value in [0, 1].
float SrgbToLinear(float v);

/// Writes the EXR and the PNG of an image atomically as a pair: both go to temporary files in
/// the target directory first and are renamed into place only when both are complete, so a
/// failure leaves neither a partial file nor a stale half of the pair.
/// `layers` go into the EXR only; the PNG shows rgb alone.
void WriteImagePair(const std::string& exr_path, const std::string& png_path, const RgbImage& image,
                    std::span<const ImageLayer> layers = {});

}  // namespace lanes
