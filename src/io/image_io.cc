#include "io/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace lanes {

float LinearToSrgb(float v) {
  if (v <= 0.0031308f) return 12.92f * v;
  return 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float SrgbToLinear(float v) {
  if (v <= 0.04045f) return v / 12.92f;
  return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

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
  float table[256];
  for (int i = 0; i < 256; ++i) table[i] = SrgbToLinear(float(i) / 255.0f);
  RgbImage image;
  image.width = int(png.width);
  image.height = int(png.height);
  image.rgb.resize(bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) image.rgb[i] = table[bytes[i]];
  return image;
}

void WriteExr(const std::string& path, const RgbImage& image, std::span<const ImageLayer> layers) {
  try {
    Imf::Header header(image.width, image.height);
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    const size_t xs = 3 * sizeof(float), ys = xs * size_t(image.width);
    char* base = reinterpret_cast<char*>(const_cast<float*>(image.rgb.data()));
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    for (const ImageLayer& layer : layers) {
      const size_t stride = layer.channels.size() * sizeof(float);
      if (layer.values.size() != layer.channels.size() * size_t(image.width) * image.height)
        throw Error(SourceLocation{path}, "layer '" + layer.name + "' does not match the image size");
      char* layer_base = reinterpret_cast<char*>(const_cast<float*>(layer.values.data()));
      for (size_t c = 0; c < layer.channels.size(); ++c) {
        const std::string channel = layer.name + "." + layer.channels[c];
        header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
        fb.insert(channel, Imf::Slice(Imf::FLOAT, layer_base + c * sizeof(float), stride, stride * size_t(image.width)));
      }
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(SourceLocation{path}, std::string("cannot write EXR: ") + e.what());
  }
}

RgbImage ReadExr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    RgbImage image;
    image.width = dw.max.x - dw.min.x + 1;
    image.height = dw.max.y - dw.min.y + 1;
    image.rgb.assign(3 * size_t(image.width) * image.height, 0.0f);
    const size_t xs = 3 * sizeof(float), ys = xs * size_t(image.width);
    // Slices are addressed by absolute pixel coordinates, so offset the base by the window.
    char* base = reinterpret_cast<char*>(image.rgb.data()) - dw.min.x * xs - dw.min.y * ys;
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys, 1, 1, 0.0));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys, 1, 1, 0.0));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys, 1, 1, 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return image;
  } catch (const std::exception& e) {
    throw Error(SourceLocation{path}, std::string("cannot read EXR: ") + e.what());
  }
}

std::vector<float> ReadExrChannel(const std::string& path, const std::string& channel, int* width, int* height) {
  try {
    Imf::InputFile file(path.c_str());
    if (!file.header().channels().findChannel(channel))
      throw Error(SourceLocation{path}, "EXR has no channel '" + channel + "'");
    const Imath::Box2i dw = file.header().dataWindow();
    *width = dw.max.x - dw.min.x + 1;
    *height = dw.max.y - dw.min.y + 1;
    std::vector<float> values(size_t(*width) * size_t(*height));
    const size_t xs = sizeof(float), ys = xs * size_t(*width);
    char* base = reinterpret_cast<char*>(values.data()) - dw.min.x * xs - dw.min.y * ys;
    Imf::FrameBuffer fb;
    fb.insert(channel, Imf::Slice(Imf::FLOAT, base, xs, ys, 1, 1, 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return values;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(SourceLocation{path}, std::string("cannot read EXR: ") + e.what());
  }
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
                    std::span<const ImageLayer> layers) {
  // The libraries write by file name, so the pair shares the temporary naming, not the writer.
  const std::string exr_tmp = TemporaryPathFor(exr_path), png_tmp = TemporaryPathFor(png_path);
  try {
    WriteExr(exr_tmp, image, layers);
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
