#include "io/image_io.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_recorder.h"

namespace lanes {

RgbImage ReadPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(SourceLocation{path}, "cannot read PNG: " + message);
  }
  // libpng converts every colour type and depth to 8-bit sRGB RGB (compositing any alpha over
  // black), so one decode table covers them all.
  png.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> bytes(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(SourceLocation{path}, "cannot decode PNG: " + message);
  }
  InputRecorder::RecordFile(path);  // for the scene's input hash, when one is taken
  float table[256];
  for (int i = 0; i < 256; ++i) table[i] = SrgbToLinear(float(i) / 255.0f);
  RgbImage image;
  image.width = int(png.width);
  image.height = int(png.height);
  image.rgb.resize(bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) image.rgb[i] = table[bytes[i]];
  return image;
}

void WritePng(const std::string& path, const RgbImage& image) {
  std::vector<unsigned char> bytes(3 * size_t(image.width) * image.height);
  for (size_t i = 0; i < bytes.size(); ++i) {
    float v = image.rgb[i];
    v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    bytes[i] = (unsigned char)std::clamp(255.0f * LinearToSrgb(v) + 0.5f, 0.0f, 255.0f);
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(image.width);
  png.height = png_uint_32(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, bytes.data(), 0, nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    throw Error(SourceLocation{path}, "cannot write PNG: " + message);
  }
}

void WriteImagePair(const std::string& exr_path, const std::string& png_path, const RgbImage& image,
                    std::span<const ImageLayer> layers, const ExrHeader& header) {
  // The libraries write by file name, so the pair shares the temporary naming, not the writer.
  const std::string exr_tmp = TemporaryPathFor(exr_path), png_tmp = TemporaryPathFor(png_path);
  try {
    WriteExr(exr_tmp, image, layers, header);
    WritePng(png_tmp, image);
    std::filesystem::rename(exr_tmp, exr_path);
    std::filesystem::rename(png_tmp, png_path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(exr_tmp, ignored);
    std::filesystem::remove(png_tmp, ignored);
    if (dynamic_cast<const Error*>(&e)) throw;
    throw Error(SourceLocation{exr_path}, std::string("cannot write output: ") + e.what());
  }
}

}  // namespace lanes
