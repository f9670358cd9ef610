#pragma once
// A small raster plotter for the report figures: axes with ticks and numeric labels (built-in
// bitmap font), linear or logarithmic x, polylines, markers and coloured segments (arrows, force
// chains), optionally at equal scale on both axes.

#include "io/report/png_writer.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ballast::io::report {

/// An sRGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// One data series: a polyline and/or markers.
struct Series {
  std::string label;  ///< legend entry (empty: none)
  std::vector<double> x, y;
  Rgb color{31, 119, 180};
  int line_width = 2;  ///< pixels; 0 = no line
  bool markers = false;
};

/// A segment in data coordinates (a displacement arrow, a force-chain line).
struct Segment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  Rgb color{0, 0, 0};
  int width = 1;  ///< pixels
  bool arrow = false;
};

/// A whole figure.
struct Plot {
  std::string title, x_label, y_label;
  bool log_x = false;
  bool equal_aspect = false;  ///< one data unit is as many pixels on x as on y
  std::vector<Series> series;
  std::vector<Segment> segments;
  int width = 800, height = 560;
};

/// Colour of t in [0, 1] on a blue - green - yellow - red ramp.
Rgb ramp_color(double t);

/// Tick positions for [lo, hi]: multiples of 1, 2 or 5 x 10^k, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
/// Decade ticks 10^k within [lo, hi] (lo > 0).
std::vector<double> decade_ticks(double lo, double hi);
/// A tick label: as few decimals as the tick spacing needs.
std::string tick_label(double value, double spacing);

/// Draws text with the bitmap font; (x, y) is the top-left corner; `vertical` reads bottom to top.
void draw_text(Image& img, int x, int y, const std::string& text, Rgb color, int scale = 1, bool vertical = false);
/// Draws a line `width` pixels wide between two pixel positions (clipped to the image).
void draw_line(Image& img, double x0, double y0, double x1, double y1, Rgb color, int width = 1);

/// Renders `plot`; a figure without data gets its axes and the note "no data".
Image render_plot(const Plot& plot);

}  // namespace ballast::io::report
