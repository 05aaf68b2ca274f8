#include "io/png_samples.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/input_recorder.h"

namespace lanes {
namespace {

struct ErrorSink {
  char message[256] = "";
};

void OnError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message);
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}

/// The libpng part, with no C++ object of its own between setjmp and a longjmp: the buffers
/// live in the caller. Returns false (sink->message says why) on a libpng error.
bool Decode(std::FILE* file, ErrorSink* sink, PngSamples* out, std::vector<unsigned char>* bytes,
            std::vector<png_bytep>* rows) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, sink, OnError, OnWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  depth = png_get_bit_depth(png, info);
  type = png_get_color_type(png, info);
  out->width = int(png_get_image_width(png, info));
  out->height = int(png_get_image_height(png, info));
  out->bit_depth = depth;
  out->channels = type == PNG_COLOR_TYPE_GRAY ? 1 : type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                  : type == PNG_COLOR_TYPE_RGB ? 3 : 4;
  const size_t row_bytes = png_get_rowbytes(png, info);
  bytes->resize(row_bytes * size_t(out->height));
  rows->resize(size_t(out->height));
  for (size_t y = 0; y < rows->size(); ++y) (*rows)[y] = bytes->data() + y * row_bytes;
  png_read_image(png, rows->data());
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

PngSamples ReadPngSamples(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(SourceLocation{path}, std::string("cannot open PNG: ") + std::strerror(errno));
  ErrorSink sink;
  PngSamples out;
  std::vector<unsigned char> bytes;
  std::vector<png_bytep> rows;
  const bool ok = Decode(file, &sink, &out, &bytes, &rows);
  std::fclose(file);
  if (!ok) throw Error(SourceLocation{path}, std::string("cannot decode PNG: ") + sink.message);
  if (out.bit_depth != 8 && out.bit_depth != 16)
    throw Error(SourceLocation{path}, "PNG bit depth " + std::to_string(out.bit_depth) + " is not supported");
  InputRecorder::RecordFile(path);  // for the scene's input hash, when one is taken
  const size_t count = size_t(out.width) * size_t(out.height) * size_t(out.channels);
  out.samples.resize(count);
  // 16-bit samples are big-endian in the file (PNG specification, section 7.1).
  for (size_t i = 0; i < count; ++i)
    out.samples[i] = out.bit_depth == 8 ? bytes[i] : uint16_t(bytes[2 * i] << 8 | bytes[2 * i + 1]);
  return out;
}

}  // namespace lanes
