#include "harness/plot_png.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"

namespace lanes {
namespace {

constexpr int kGlyphW = 5, kGlyphH = 7, kAdvance = kGlyphW + 1;

/// A 5x7 glyph: '#' pixels set, '.' clear, top row first.
struct Glyph {
  char c;
  const char* rows[kGlyphH];
};

// Drawn for this chart; lower case is mapped to upper case before lookup.
constexpr Glyph kFont[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"####.", "....#", "....#", ".###.", "....#", "....#", "####."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {".###.", "#....", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "....#", ".###."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'/', {"....#", "....#", "...#.", "..#..", ".#...", "#....", "#...."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'[', {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."}},
    {']', {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."}},
    {'%', {"##..#", "##..#", "...#.", "..#..", ".#...", "#..##", "#..##"}},
    {'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
    {'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
    {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
    {'!', {"..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."}},
    {'\'', {"..#..", "..#..", ".....", ".....", ".....", ".....", "....."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
};

const Glyph& GlyphFor(char c) {
  const char upper = char(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == upper) return g;
  for (const Glyph& g : kFont)
    if (g.c == '?') return g;
  return kFont[0];
}

void SetPixel(RgbImage* image, int x, int y, const float rgb[3]) {
  if (x < 0 || y < 0 || x >= image->width || y >= image->height) return;
  float* p = &image->rgb[3 * (size_t(y) * image->width + x)];
  p[0] = rgb[0];
  p[1] = rgb[1];
  p[2] = rgb[2];
}

void FillRect(RgbImage* image, int x0, int y0, int x1, int y1, const float rgb[3]) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image->width);
  y1 = std::min(y1, image->height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) SetPixel(image, x, y, rgb);
}

/// 1, 2, 2.5 or 5 times a power of ten, at least v: a y range that reads at a glance.
double NiceCeil(double v) {
  if (!(v > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= v * (1 - 1e-9)) return m * p;
  return 10.0 * p;
}

std::string TickLabel(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

void SeriesColor(size_t i, float rgb[3]) {
  // A colour-blind-friendly categorical palette (Tableau 10), given in sRGB.
  static constexpr unsigned kPalette[] = {0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2, 0x59a14f,
                                          0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac};
  const unsigned c = kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
  rgb[0] = SrgbToLinear(float((c >> 16) & 0xff) / 255.0f);
  rgb[1] = SrgbToLinear(float((c >> 8) & 0xff) / 255.0f);
  rgb[2] = SrgbToLinear(float(c & 0xff) / 255.0f);
}

int TextWidth(const std::string& text, int scale) {
  return text.empty() ? 0 : (int(text.size()) * kAdvance - 1) * scale;
}

void DrawText(RgbImage* image, int x, int y, const std::string& text, const float rgb[3], int scale) {
  for (size_t i = 0; i < text.size(); ++i) {
    const Glyph& g = GlyphFor(text[i]);
    const int gx = x + int(i) * kAdvance * scale;
    for (int row = 0; row < kGlyphH; ++row)
      for (int col = 0; col < kGlyphW; ++col)
        if (g.rows[row][col] == '#')
          FillRect(image, gx + col * scale, y + row * scale, gx + (col + 1) * scale, y + (row + 1) * scale, rgb);
  }
}

RgbImage RenderBarChart(const BarChart& chart, int width, int height) {
  LANES_CHECK(width >= 200 && height >= 150);
  RgbImage image{width, height, std::vector<float>(3 * size_t(width) * height, 1.0f)};
  const float black[3] = {0, 0, 0};
  const float grid[3] = {0.75f, 0.75f, 0.75f};
  const float axis_grey[3] = {0.2f, 0.2f, 0.2f};

  DrawText(&image, (width - TextWidth(chart.title, 2)) / 2, 10, chart.title, black, 2);
  // Legend: a row of swatches under the title.
  int legend_width = 0;
  for (const std::string& s : chart.series) legend_width += 14 + TextWidth(s) + 18;
  int lx = std::max(10, (width - legend_width) / 2);
  for (size_t i = 0; i < chart.series.size(); ++i) {
    float c[3];
    SeriesColor(i, c);
    FillRect(&image, lx, 34, lx + 10, 44, c);
    DrawText(&image, lx + 14, 36, chart.series[i], black);
    lx += 14 + TextWidth(chart.series[i]) + 18;
  }

  const int left = 64, right = width - 16, top = 64, bottom = height - 56;
  double max_value = 0;
  for (const BarChart::Group& g : chart.groups)
    for (double v : g.values)
      if (std::isfinite(v)) max_value = std::max(max_value, v);
  const double y_max = NiceCeil(max_value);
  constexpr int kTicks = 5;
  const double step = y_max / kTicks;
  auto y_of = [&](double v) { return bottom - int(std::lround((bottom - top) * std::clamp(v / y_max, 0.0, 1.0))); };
  for (int t = 0; t <= kTicks; ++t) {
    const int y = y_of(step * t);
    FillRect(&image, left, y, right, y + 1, t == 0 ? axis_grey : grid);
    const std::string label = TickLabel(step * t, step);
    DrawText(&image, left - 6 - TextWidth(label), y - 3, label, black);
  }
  DrawText(&image, 8, top - 14, chart.y_label, black);
  FillRect(&image, left, top, left + 1, bottom + 1, axis_grey);

  // Horizontal layout in units: a group is one unit, a change of section adds a gap.
  const size_t n = chart.groups.size();
  if (n == 0) return image;
  constexpr double kSectionGap = 0.6;
  std::vector<double> start(n);
  double units = 0.25;
  for (size_t i = 0; i < n; ++i) {
    if (i > 0 && chart.groups[i].section != chart.groups[i - 1].section) units += kSectionGap;
    start[i] = units;
    units += 1.0;
  }
  units += 0.25;
  const double unit_px = double(right - left - 2) / units;
  auto x_of = [&](double u) { return left + 2 + int(std::lround(u * unit_px)); };

  for (size_t i = 0; i < n; ++i) {
    const BarChart::Group& g = chart.groups[i];
    const size_t bars = std::max<size_t>(g.values.size(), 1);
    const double bar_units = 0.8 / double(bars);
    for (size_t s = 0; s < g.values.size(); ++s) {
      const double v = g.values[s];
      if (!std::isfinite(v) || v <= 0) continue;
      float c[3];
      SeriesColor(s, c);
      const int x0 = x_of(start[i] + 0.1 + bar_units * double(s));
      const int x1 = std::max(x0 + 1, x_of(start[i] + 0.1 + bar_units * double(s + 1)) - 1);
      FillRect(&image, x0, y_of(v), x1, bottom, c);
    }
    const int center = x_of(start[i] + 0.5);
    DrawText(&image, center - TextWidth(g.label) / 2, bottom + 6, g.label, black);
  }
  // Section names centred under their runs of groups, with a rule marking the run.
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && chart.groups[j].section == chart.groups[i].section) ++j;
    const int x0 = x_of(start[i] + 0.05), x1 = x_of(start[j - 1] + 0.95);
    if (!chart.groups[i].section.empty()) {
      FillRect(&image, x0, bottom + 18, x1, bottom + 19, axis_grey);
      DrawText(&image, (x0 + x1 - TextWidth(chart.groups[i].section, 2)) / 2, bottom + 24,
               chart.groups[i].section, black, 2);
    }
    i = j;
  }
  return image;
}

void WriteBarChartPng(const std::string& path, const BarChart& chart, int width, int height) {
  const RgbImage image = RenderBarChart(chart, width, height);
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  try {
    WritePng(tmp, image);
  } catch (const Error&) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw Error(SourceLocation{path}, "cannot write PNG");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(SourceLocation{path}, "cannot write PNG: " + ec.message());
  }
}

}  // namespace lanes
