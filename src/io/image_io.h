#pragma once
// Image files: EXR (linear float RGB and extra layers, through OpenEXR; io/exr_io.cc) with a
// crop's place in its frame and lanes' render stamp, and PNG (8-bit sRGB, through libpng).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/pixel_window.h"
#include "core/srgb.h"  // LinearToSrgb, SrgbToLinear, which the PNG codecs use

namespace lanes {

/// Extra channels written beside R, G, B in an EXR (render passes for denoisers): channel
/// names are "<name>.<channel>", or the channel's alone for the unnamed layer (name "": an
/// rgba film's A), values interleaved per pixel like rgb.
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

/// What lanes records about how an image was rendered, as OpenEXR custom attributes in the
/// header of every EXR it writes, so that a merge can refuse parts of different renders:
///   lanes.sceneHash  string, 16 hex digits (Scene::input_hash: scene XML, meshes, images)
///   lanes.spp        int, samples per pixel
///   lanes.seed       string, the decimal seed (64 bits do not fit OpenEXR's int)
///   lanes.partial    int, 1 for an interrupted render's image
/// The frame's size is the header's display window; the integrator, filter and camera are in
/// the scene file, so in its hash.
struct RenderStamp {
  uint64_t scene_hash = 0;
  int spp = 0;
  uint64_t seed = 0;
  bool partial = false;
  bool operator==(const RenderStamp&) const = default;
};

/// An EXR's place in its frame and the render it came from.
struct ExrHeader {
  /// The whole frame (OpenEXR's display window); empty means the same as data.
  PixelWindow display;
  /// The pixels the file holds (OpenEXR's data window), inside display; empty means the
  /// image's own size at (0, 0).
  PixelWindow data;
  /// Absent when the file has no lanes.* attributes (not written by lanes render).
  std::optional<RenderStamp> stamp;
};

/// An EXR read whole: its header, R, G, B, and every other channel grouped into layers.
struct ExrImage {
  ExrHeader header;  ///< windows filled in as the file has them
  RgbImage image;    ///< the data window's pixels (a channel of R, G, B the file lacks is 0)
  std::vector<ImageLayer> layers;     ///< "name.channel" channels, by name, in the file's order
  std::vector<std::string> channels;  ///< every channel's full name, in the file's order
};

/// Writes R, G, B (and every layer) as 32-bit float channels, with the header's windows and
/// stamp (image must be the size of the data window). Throws Error on failure.
void WriteExr(const std::string& path, const RgbImage& image, std::span<const ImageLayer> layers = {},
              const ExrHeader& header = {});
/// Reads R, G, B of the data window (missing channels read as 0). Throws Error on failure.
RgbImage ReadExr(const std::string& path);
/// Reads every channel and the header. Channels must be R, G, B, "layer.channel" or a bare
/// name (A; read into the unnamed layer). Throws
/// Error naming the file when it cannot be read, or its lanes.* attributes are malformed.
ExrImage ReadExrImage(const std::string& path);
/// Reads one float channel by its full name (e.g. "albedo.R"), width × height values, row-major.
/// Throws Error if the file cannot be read or has no such channel.
std::vector<float> ReadExrChannel(const std::string& path, const std::string& channel, int* width, int* height);
/// Writes an 8-bit sRGB PNG: each linear value clamped to [0, 1], encoded with the sRGB curve.
void WritePng(const std::string& path, const RgbImage& image);
/// Reads a PNG (any bit depth or colour type; alpha is dropped) and decodes its 8-bit sRGB
/// values to linear RGB. Throws Error naming the file when it cannot be read or decoded.
RgbImage ReadPng(const std::string& path);

/// Writes the EXR and the PNG of an image atomically as a pair: both go to temporary files in
/// the target directory first and are renamed into place only when both are complete, so a
/// failure leaves neither a partial file nor a stale half of the pair.
/// `layers` go into the EXR only; the PNG shows rgb alone.
/// `header` goes into the EXR (a crop's PNG holds just the crop's pixels).
void WriteImagePair(const std::string& exr_path, const std::string& png_path, const RgbImage& image,
                    std::span<const ImageLayer> layers = {}, const ExrHeader& header = {});

}  // namespace lanes
