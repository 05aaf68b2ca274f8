#pragma once
// A grouped bar chart drawn straight into an RGB image (no plotting dependency), with a tiny
// built-in 5x7 bitmap font for the title, axis, labels and legend. Letters are drawn in upper
// case: the font has no lower case, and chart labels read fine without it.

#include <string>
#include <vector>

#include "io/image_io.h"

namespace lanes {

/// Bars in groups: every group has one value per series, drawn side by side in the series'
/// colours; consecutive groups with the same `section` get that section's name beneath them.
struct BarChart {
  struct Group {
    std::string label;            ///< under the group's bars
    std::string section;          ///< under a run of groups (may be empty)
    std::vector<double> values;   ///< one per series; NaN or <= 0 draws no bar
  };
  std::string title;
  std::string y_label;            ///< e.g. "MRAYS/S"
  std::vector<std::string> series;
  std::vector<Group> groups;
};

/// Draws the chart on a white width x height image (linear RGB, as WritePng expects): a y axis
/// from 0 to a rounded maximum with labelled ticks, the bars, their labels, and a legend.
RgbImage RenderBarChart(const BarChart& chart, int width = 1280, int height = 640);

/// RenderBarChart, written as PNG through a temporary file and a rename. Throws Error.
void WriteBarChartPng(const std::string& path, const BarChart& chart, int width = 1280,
                      int height = 640);

/// The colour (linear RGB) bars of series i are drawn in: a fixed palette, repeating.
void SeriesColor(size_t i, float rgb[3]);

/// Width in pixels of `text` drawn with the built-in font at `scale`.
int TextWidth(const std::string& text, int scale = 1);

/// Draws `text` with its top-left corner at (x, y), clipped to the image.
void DrawText(RgbImage* image, int x, int y, const std::string& text, const float rgb[3], int scale = 1);

}  // namespace lanes
