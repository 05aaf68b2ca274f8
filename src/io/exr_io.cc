// The EXR half of io/image_io.h: float channels through OpenEXR, the data and display
// windows of a crop, and lanes' render stamp as custom header attributes.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "core/error.h"
#include "core/input_recorder.h"
#include "io/image_io.h"

namespace lanes {
namespace {

constexpr const char* kSceneHashAttribute = "lanes.sceneHash";
constexpr const char* kSppAttribute = "lanes.spp";
constexpr const char* kSeedAttribute = "lanes.seed";
constexpr const char* kPartialAttribute = "lanes.partial";

// OpenEXR boxes are inclusive; PixelWindow's upper bounds are exclusive.
Imath::Box2i ToBox(const PixelWindow& w) { return Imath::Box2i({w.x0, w.y0}, {w.x1 - 1, w.y1 - 1}); }
PixelWindow FromBox(const Imath::Box2i& b) { return {b.min.x, b.min.y, b.max.x + 1, b.max.y + 1}; }

void WriteStamp(const RenderStamp& stamp, Imf::Header* header) {
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(stamp.scene_hash));
  header->insert(kSceneHashAttribute, Imf::StringAttribute(hash));
  header->insert(kSppAttribute, Imf::IntAttribute(stamp.spp));
  header->insert(kSeedAttribute, Imf::StringAttribute(std::to_string(stamp.seed)));
  header->insert(kPartialAttribute, Imf::IntAttribute(stamp.partial ? 1 : 0));
}

/// Parses a whole unsigned number in `base`; false on anything else.
bool ParseUnsigned(const std::string& text, int base, uint64_t* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value, base);
  return !text.empty() && ec == std::errc() && ptr == end;
}

/// The stamp, if the header has lanes' attributes; all of them must then be there and valid.
std::optional<RenderStamp> ReadStamp(const Imf::Header& header, const std::string& path) {
  const auto* hash = header.findTypedAttribute<Imf::StringAttribute>(kSceneHashAttribute);
  const auto* spp = header.findTypedAttribute<Imf::IntAttribute>(kSppAttribute);
  const auto* seed = header.findTypedAttribute<Imf::StringAttribute>(kSeedAttribute);
  const auto* partial = header.findTypedAttribute<Imf::IntAttribute>(kPartialAttribute);
  if (!hash && !spp && !seed && !partial) return std::nullopt;
  const auto missing = [&](const char* name) {
    return Error(SourceLocation{path}, std::string("EXR header has lanes attributes but no valid '") + name + "'");
  };
  RenderStamp stamp;
  if (!hash || hash->value().size() != 16 || !ParseUnsigned(hash->value(), 16, &stamp.scene_hash))
    throw missing(kSceneHashAttribute);
  if (!spp || spp->value() < 1) throw missing(kSppAttribute);
  stamp.spp = spp->value();
  if (!seed || !ParseUnsigned(seed->value(), 10, &stamp.seed)) throw missing(kSeedAttribute);
  if (!partial || (partial->value() != 0 && partial->value() != 1)) throw missing(kPartialAttribute);
  stamp.partial = partial->value() == 1;
  return stamp;
}

/// A frame-buffer slice for channel c of `channels` interleaved floats per pixel, addressed by
/// absolute pixel coordinates as OpenEXR wants (base offset by the data window's corner).
Imf::Slice InterleavedSlice(const float* values, size_t channels, size_t c, const PixelWindow& data) {
  const size_t xs = channels * sizeof(float), ys = xs * size_t(data.width());
  char* base = reinterpret_cast<char*>(const_cast<float*>(values)) + c * sizeof(float);
  base -= ptrdiff_t(data.x0) * ptrdiff_t(xs) + ptrdiff_t(data.y0) * ptrdiff_t(ys);
  return Imf::Slice(Imf::FLOAT, base, xs, ys, 1, 1, 0.0);
}

/// The slices of R, G, B into an interleaved rgb buffer of the data window.
void InsertRgbSlices(const float* rgb, const PixelWindow& data, Imf::FrameBuffer* fb) {
  const char* names[] = {"R", "G", "B"};
  for (size_t c = 0; c < 3; ++c) fb->insert(names[c], InterleavedSlice(rgb, 3, c, data));
}

/// Runs f, turning OpenEXR's exceptions (it throws std::exception subclasses) into an Error
/// naming the file: "cannot <verb> EXR: <reason>".
template <class F>
auto WithExrErrors(const std::string& path, const char* verb, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(SourceLocation{path}, std::string("cannot ") + verb + " EXR: " + e.what());
  }
}

/// "layer.channel", or the channel alone for the unnamed layer (alpha's A).
std::string ChannelName(const std::string& layer, const std::string& channel) {
  return layer.empty() ? channel : layer + "." + channel;
}

}  // namespace

void WriteExr(const std::string& path, const RgbImage& image, std::span<const ImageLayer> layers,
              const ExrHeader& exr_header) {
  WithExrErrors(path, "write", [&] {
    const PixelWindow data = exr_header.data.empty() ? PixelWindow{0, 0, image.width, image.height} : exr_header.data;
    const PixelWindow display = exr_header.display.empty() ? data : exr_header.display;
    if (data.width() != image.width || data.height() != image.height)
      throw Error(SourceLocation{path}, "the data window does not match the image size");
    if (data.x0 < display.x0 || data.y0 < display.y0 || data.x1 > display.x1 || data.y1 > display.y1)
      throw Error(SourceLocation{path}, "the data window does not lie in the display window");
    Imf::Header header(ToBox(display), ToBox(data));
    if (exr_header.stamp) WriteStamp(*exr_header.stamp, &header);
    Imf::FrameBuffer fb;
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    InsertRgbSlices(image.rgb.data(), data, &fb);
    for (const ImageLayer& layer : layers) {
      if (layer.values.size() != layer.channels.size() * size_t(image.width) * image.height)
        throw Error(SourceLocation{path}, "layer '" + layer.name + "' does not match the image size");
      for (size_t c = 0; c < layer.channels.size(); ++c) {
        const std::string channel = ChannelName(layer.name, layer.channels[c]);
        header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
        fb.insert(channel, InterleavedSlice(layer.values.data(), layer.channels.size(), c, data));
      }
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  });
}

RgbImage ReadExr(const std::string& path) {
  return WithExrErrors(path, "read", [&] {
    Imf::InputFile file(path.c_str());
    const PixelWindow data = FromBox(file.header().dataWindow());
    RgbImage image;
    image.width = data.width();
    image.height = data.height();
    image.rgb.assign(3 * size_t(image.width) * image.height, 0.0f);
    Imf::FrameBuffer fb;
    InsertRgbSlices(image.rgb.data(), data, &fb);
    file.setFrameBuffer(fb);
    file.readPixels(data.y0, data.y1 - 1);
    InputRecorder::RecordFile(path);  // for the scene's input hash, when one is taken
    return image;
  });
}

ExrImage ReadExrImage(const std::string& path) {
  return WithExrErrors(path, "read", [&] {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    ExrImage out;
    out.header.data = FromBox(header.dataWindow());
    out.header.display = FromBox(header.displayWindow());
    out.header.stamp = ReadStamp(header, path);
    const PixelWindow& data = out.header.data;
    const size_t pixels = size_t(data.width()) * size_t(data.height());
    out.image.width = data.width();
    out.image.height = data.height();
    out.image.rgb.assign(3 * pixels, 0.0f);
    // Group "layer.channel" names first, so each layer's buffer is sized before slicing into it.
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
      const std::string name = it.name();
      out.channels.push_back(name);
      if (name == "R" || name == "G" || name == "B") continue;
      const size_t dot = name.rfind('.');
      // A bare channel (A) goes to the unnamed layer.
      const bool bare = dot == std::string::npos && !name.empty();
      if (!bare && (dot == std::string::npos || dot == 0 || dot + 1 == name.size()))
        throw Error(SourceLocation{path}, "channel '" + name + "' is neither a plain name nor 'layer.channel'");
      const std::string layer_name = bare ? std::string() : name.substr(0, dot);
      auto layer = std::find_if(out.layers.begin(), out.layers.end(),
                                [&](const ImageLayer& l) { return l.name == layer_name; });
      if (layer == out.layers.end()) layer = out.layers.insert(layer, {layer_name, {}, {}});
      layer->channels.push_back(bare ? name : name.substr(dot + 1));
    }
    Imf::FrameBuffer fb;
    InsertRgbSlices(out.image.rgb.data(), data, &fb);
    for (ImageLayer& layer : out.layers) {
      layer.values.assign(layer.channels.size() * pixels, 0.0f);
      for (size_t c = 0; c < layer.channels.size(); ++c)
        fb.insert(ChannelName(layer.name, layer.channels[c]),
                  InterleavedSlice(layer.values.data(), layer.channels.size(), c, data));
    }
    file.setFrameBuffer(fb);
    file.readPixels(data.y0, data.y1 - 1);
    return out;
  });
}

std::vector<float> ReadExrChannel(const std::string& path, const std::string& channel, int* width, int* height) {
  return WithExrErrors(path, "read", [&] {
    Imf::InputFile file(path.c_str());
    if (!file.header().channels().findChannel(channel))
      throw Error(SourceLocation{path}, "EXR has no channel '" + channel + "'");
    const PixelWindow data = FromBox(file.header().dataWindow());
    *width = data.width();
    *height = data.height();
    std::vector<float> values(size_t(*width) * size_t(*height));
    Imf::FrameBuffer fb;
    fb.insert(channel, InterleavedSlice(values.data(), 1, 0, data));
    file.setFrameBuffer(fb);
    file.readPixels(data.y0, data.y1 - 1);
    return values;
  });
}

}  // namespace lanes
