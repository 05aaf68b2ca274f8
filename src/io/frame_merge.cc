#include "io/frame_merge.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <set>
#include <tuple>
#include <vector>

#include "core/error.h"

namespace lanes {
namespace {

std::string HashText(uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string SizeText(const PixelWindow& w) {
  return std::to_string(w.width()) + "x" + std::to_string(w.height()) + " " + DescribeWindow(w);
}

/// The window both a and b cover (empty if none).
PixelWindow Intersection(const PixelWindow& a, const PixelWindow& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

bool Contains(const PixelWindow& outer, const PixelWindow& inner) {
  return inner.x0 >= outer.x0 && inner.y0 >= outer.y0 && inner.x1 <= outer.x1 && inner.y1 <= outer.y1;
}

/// Throws unless field `name` has the same value in both parts.
void CheckSame(const FramePart& first, const FramePart& other, const char* what, const char* name,
               const std::string& a, const std::string& b) {
  if (a == b) return;
  throw Error(first.path + " and " + other.path + " are from " + what + ": " + name + " is " + a + " in " +
              first.path + " but " + b + " in " + other.path);
}

/// A rectangle of the frame that no part covers, or an empty window when they cover it all.
/// The parts' edges cut the frame into cells that each part covers wholly or not at all; each
/// part marks its cells, so the cost is the number of cells (at most (2n + 2)^2 for n parts,
/// whatever the frame's size), not the number of pixels.
PixelWindow FindGap(const PixelWindow& frame, std::span<const FramePart> parts) {
  std::vector<int> xs{frame.x0, frame.x1}, ys{frame.y0, frame.y1};
  for (const FramePart& p : parts) {
    xs.insert(xs.end(), {p.exr.header.data.x0, p.exr.header.data.x1});
    ys.insert(ys.end(), {p.exr.header.data.y0, p.exr.header.data.y1});
  }
  for (std::vector<int>* v : {&xs, &ys}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const auto index = [](const std::vector<int>& v, int value) {
    return size_t(std::lower_bound(v.begin(), v.end(), value) - v.begin());
  };
  const size_t columns = xs.size() - 1;
  std::vector<char> covered(columns * (ys.size() - 1), 0);
  for (const FramePart& p : parts) {
    const PixelWindow& w = p.exr.header.data;
    for (size_t j = index(ys, w.y0); j < index(ys, w.y1); ++j)
      for (size_t i = index(xs, w.x0); i < index(xs, w.x1); ++i) covered[j * columns + i] = 1;
  }
  for (size_t j = 0; j + 1 < ys.size(); ++j)
    for (size_t i = 0; i < columns; ++i) {
      if (covered[j * columns + i]) continue;
      // Grow the cell along its row while the next cells are uncovered too: a whole missing
      // crop reads as one rectangle rather than as its first sliver.
      size_t end = i + 1;
      while (end < columns && !covered[j * columns + end]) ++end;
      return {xs[i], ys[j], xs[end], ys[j + 1]};
    }
  return {};
}

/// Copies `channels` interleaved floats per pixel of a part's window into the frame's buffer.
void CopyRows(const std::vector<float>& from, const PixelWindow& window, const PixelWindow& frame,
              size_t channels, std::vector<float>* to) {
  const size_t row = size_t(window.width()) * channels;
  for (int y = window.y0; y < window.y1; ++y) {
    const size_t src = size_t(y - window.y0) * row;
    const size_t dst = (size_t(y - frame.y0) * size_t(frame.width()) + size_t(window.x0 - frame.x0)) * channels;
    std::memcpy(to->data() + dst, from.data() + src, row * sizeof(float));
  }
}

}  // namespace

std::string DescribeWindow(const PixelWindow& w) {
  return "[" + std::to_string(w.x0) + "," + std::to_string(w.x1) + ") x [" + std::to_string(w.y0) + "," +
         std::to_string(w.y1) + ")";
}

void CheckFrameParts(std::span<const FramePart> parts) {
  if (parts.empty()) throw Error("no parts to merge");
  for (const FramePart& p : parts) {
    if (!p.exr.header.stamp)
      throw Error(SourceLocation{p.path},
                  "not a lanes render: its EXR header has no lanes.* attributes (scene hash, spp, seed), "
                  "so nothing says which render it belongs to");
    if (p.exr.header.stamp->partial)
      throw Error(SourceLocation{p.path}, "is the partial image of an interrupted render; render its region again");
  }
  const FramePart& first = parts[0];
  const RenderStamp& s0 = *first.exr.header.stamp;
  const std::set<std::string> channels0(first.exr.channels.begin(), first.exr.channels.end());
  for (const FramePart& p : parts.subspan(1)) {
    const RenderStamp& s = *p.exr.header.stamp;
    CheckSame(first, p, "frames of different sizes", "the frame (display window)",
              SizeText(first.exr.header.display), SizeText(p.exr.header.display));
    CheckSame(first, p, "different scenes", "the scene hash (lanes.sceneHash)", HashText(s0.scene_hash),
              HashText(s.scene_hash));
    CheckSame(first, p, "renders with different settings", "spp (lanes.spp)", std::to_string(s0.spp),
              std::to_string(s.spp));
    CheckSame(first, p, "renders with different settings", "the seed (lanes.seed)", std::to_string(s0.seed),
              std::to_string(s.seed));
    const std::set<std::string> channels(p.exr.channels.begin(), p.exr.channels.end());
    for (const auto& [a, b, name_a, name_b] :
         {std::tuple{&channels0, &channels, &first.path, &p.path}, std::tuple{&channels, &channels0, &p.path, &first.path}})
      for (const std::string& c : *a)
        if (!b->count(c))
          throw Error(*name_a + " and " + *name_b + " have different channels: " + *name_a + " has '" + c + "', " +
                      *name_b + " has not (render every part with the same --aov)");
  }
  const PixelWindow& frame = first.exr.header.display;
  for (const FramePart& p : parts)
    if (!Contains(frame, p.exr.header.data))
      throw Error(SourceLocation{p.path}, "its pixels " + DescribeWindow(p.exr.header.data) +
                                              " do not lie in the frame " + DescribeWindow(frame));
  for (size_t i = 0; i < parts.size(); ++i)
    for (size_t j = i + 1; j < parts.size(); ++j) {
      const PixelWindow overlap = Intersection(parts[i].exr.header.data, parts[j].exr.header.data);
      if (overlap.empty()) continue;
      if (parts[i].path == parts[j].path) throw Error(parts[i].path + " is given twice");
      throw Error(parts[i].path + " and " + parts[j].path + " overlap in pixels " + DescribeWindow(overlap));
    }
  const PixelWindow gap = FindGap(frame, parts);
  if (!gap.empty())
    throw Error("the parts leave pixels " + DescribeWindow(gap) + " uncovered (first missing pixel (" +
                std::to_string(gap.x0) + ", " + std::to_string(gap.y0) + "); render them with --crop " +
                std::to_string(gap.x0) + "," + std::to_string(gap.y0) + "," + std::to_string(gap.x1) + "," +
                std::to_string(gap.y1) + ")");
}

ExrImage MergeFrameParts(std::span<const FramePart> parts) {
  CheckFrameParts(parts);
  const ExrImage& first = parts[0].exr;
  const PixelWindow frame = first.header.display;
  const size_t pixels = size_t(frame.width()) * size_t(frame.height());
  ExrImage out;
  out.header = {frame, frame, first.header.stamp};
  out.channels = first.channels;
  out.image = {frame.width(), frame.height(), std::vector<float>(3 * pixels)};
  for (const ImageLayer& l : first.layers)
    out.layers.push_back({l.name, l.channels, std::vector<float>(l.channels.size() * pixels)});
  for (const FramePart& p : parts) {
    const PixelWindow& window = p.exr.header.data;
    CopyRows(p.exr.image.rgb, window, frame, 3, &out.image.rgb);
    for (ImageLayer& layer : out.layers) {
      // Same channel set (checked), so the layer is there; its channels come in the same
      // order since ReadExrImage keeps the file's (sorted) order.
      const auto from = std::find_if(p.exr.layers.begin(), p.exr.layers.end(),
                                     [&](const ImageLayer& l) { return l.name == layer.name; });
      LANES_CHECK(from != p.exr.layers.end() && from->channels == layer.channels);
      CopyRows(from->values, window, frame, layer.channels.size(), &layer.values);
    }
  }
  return out;
}

}  // namespace lanes
