#include "io/report/raster_plot.hpp"

#include "io/report/bitmap_font.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ballast::io::report {
namespace {

void put(Image& img, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  auto* p = &img.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x))];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) put(img, x, y, c);
}

int text_width(const std::string& s, int scale) { return static_cast<int>(s.size()) * glyph_advance * scale; }

/// Data range of one axis.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return !(lo <= hi); }
};

/// Widens a degenerate or empty range and pads it by 5 % (linear axes).
void pad(Range& r) {
  if (r.empty()) r = {0.0, 1.0};
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.hi))) {
    const double d = r.hi == 0.0 ? 1.0 : 0.1 * std::abs(r.hi);
    r.lo -= d;
    r.hi += d;
  }
  const double d = 0.05 * (r.hi - r.lo);
  r.lo -= d;
  r.hi += d;
}

}  // namespace

Rgb ramp_color(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  // Piecewise linear through blue, cyan, green, yellow, red.
  static const Rgb stops[5] = {{40, 60, 200}, {0, 170, 220}, {40, 180, 60}, {240, 200, 0}, {215, 30, 30}};
  const double s = t * 4.0;
  const int k = std::min(3, static_cast<int>(s));
  const double f = s - k;
  auto mix = [f](std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(std::lround(a + f * (b - a))); };
  return {mix(stops[k].r, stops[k + 1].r), mix(stops[k].g, stops[k + 1].g), mix(stops[k].b, stops[k + 1].b)};
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
    const double v = k * step;
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return out;
}

std::vector<double> decade_ticks(double lo, double hi) {
  std::vector<double> out;
  if (!(lo > 0.0) || !(hi >= lo)) return out;
  for (int e = static_cast<int>(std::floor(std::log10(lo) + 1e-9)); e <= static_cast<int>(std::ceil(std::log10(hi) - 1e-9)); ++e) {
    const double v = std::pow(10.0, e);
    if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) out.push_back(v);
  }
  return out;
}

std::string tick_label(double value, double spacing) {
  char buf[32];
  const double a = std::abs(value);
  if (value != 0.0 && (a >= 1e6 || a < 1e-4)) {
    std::snprintf(buf, sizeof buf, "%.3g", value);
    return buf;
  }
  const int decimals = spacing > 0.0 ? std::clamp(static_cast<int>(std::ceil(-std::log10(spacing) - 1e-9)), 0, 6) : 2;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

void draw_text(Image& img, int x, int y, const std::string& text, Rgb color, int scale, bool vertical) {
  for (std::size_t k = 0; k < text.size(); ++k) {
    const int offset = static_cast<int>(k) * glyph_advance * scale;
    for (int gy = 0; gy < glyph_height; ++gy)
      for (int gx = 0; gx < glyph_width; ++gx) {
        if (!glyph_pixel(text[k], gx, gy)) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx) {
            if (vertical) put(img, x + gy * scale + sy, y - offset - gx * scale - sx, color);
            else put(img, x + offset + gx * scale + sx, y + gy * scale + sy, color);
          }
      }
  }
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, Rgb color, int width) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  const double len = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int n = std::min(100000, static_cast<int>(std::ceil(len)) + 1);
  const int lo = -(width - 1) / 2, hi = width / 2;
  for (int k = 0; k <= n; ++k) {
    const double t = n == 0 ? 0.0 : static_cast<double>(k) / n;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
    const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    for (int dy = lo; dy <= hi; ++dy)
      for (int dx = lo; dx <= hi; ++dx) put(img, x + dx, y + dy, color);
  }
}

Image render_plot(const Plot& plot) {
  Image img(plot.width, plot.height);
  const Rgb black{0, 0, 0}, grid{225, 225, 225};
  const int scale = 2;  // font scale for labels
  const int left = 110, right = 30, top = 50, bottom = 75;
  const int px0 = left, px1 = plot.width - right, py0 = top, py1 = plot.height - bottom;

  Range xr, yr;
  for (const auto& s : plot.series) {
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (plot.log_x && !(s.x[k] > 0.0)) continue;
      xr.add(s.x[k]);
      yr.add(s.y[k]);
    }
  }
  for (const auto& g : plot.segments) {
    xr.add(g.x0), xr.add(g.x1), yr.add(g.y0), yr.add(g.y1);
  }
  const bool no_data = xr.empty();
  if (plot.log_x) {
    if (xr.empty()) xr = {1.0, 10.0};
    xr.lo = std::pow(10.0, std::floor(std::log10(xr.lo)));
    xr.hi = std::pow(10.0, std::ceil(std::log10(xr.hi)));
    if (xr.hi <= xr.lo) xr.hi = 10.0 * xr.lo;
  } else {
    pad(xr);
  }
  pad(yr);
  if (plot.equal_aspect) {
    // Widen the range whose units per pixel are smaller, about its centre.
    const double ux = (xr.hi - xr.lo) / (px1 - px0), uy = (yr.hi - yr.lo) / (py1 - py0);
    if (ux > uy) {
      const double c = 0.5 * (yr.lo + yr.hi), h = 0.5 * ux * (py1 - py0);
      yr = {c - h, c + h};
    } else {
      const double c = 0.5 * (xr.lo + xr.hi), h = 0.5 * uy * (px1 - px0);
      xr = {c - h, c + h};
    }
  }
  auto sx = [&](double x) {
    const double t = plot.log_x ? (std::log10(x) - std::log10(xr.lo)) / (std::log10(xr.hi) - std::log10(xr.lo))
                                : (x - xr.lo) / (xr.hi - xr.lo);
    return px0 + t * (px1 - px0);
  };
  auto sy = [&](double y) { return py1 - (y - yr.lo) / (yr.hi - yr.lo) * (py1 - py0); };

  // Grid, ticks and labels.
  const std::vector<double> xt = plot.log_x ? decade_ticks(xr.lo, xr.hi) : nice_ticks(xr.lo, xr.hi);
  const std::vector<double> yt = nice_ticks(yr.lo, yr.hi);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (const double v : xt) {
    const double x = sx(v);
    draw_line(img, x, py0, x, py1, grid);
    draw_line(img, x, py1, x, py1 + 6, black);
    const std::string s = plot.log_x ? tick_label(v, v) : tick_label(v, xstep);
    draw_text(img, static_cast<int>(x) - text_width(s, scale) / 2, py1 + 12, s, black, scale);
  }
  if (plot.log_x) {  // minor ticks 2..9 x 10^k, labelled at 2 and 5 over two decades or less
    const bool label = xr.hi / xr.lo <= 100.0 * (1.0 + 1e-9);
    for (double d = xr.lo; d < xr.hi * (1.0 - 1e-9); d *= 10.0)
      for (int m = 2; m <= 9; ++m) {
        const double x = sx(m * d);
        draw_line(img, x, py1, x, py1 + 3, black);
        if (label && (m == 2 || m == 5)) {
          const std::string s = tick_label(m * d, d);
          draw_text(img, static_cast<int>(x) - text_width(s, scale) / 2, py1 + 12, s, black, scale);
        }
      }
  }
  for (const double v : yt) {
    const double y = sy(v);
    draw_line(img, px0, y, px1, y, grid);
    draw_line(img, px0 - 6, y, px0, y, black);
    const std::string s = tick_label(v, ystep);
    draw_text(img, px0 - 10 - text_width(s, scale), static_cast<int>(y) - glyph_height * scale / 2, s, black, scale);
  }
  // Frame, title and axis labels.
  draw_line(img, px0, py0, px1, py0, black);
  draw_line(img, px0, py1, px1, py1, black);
  draw_line(img, px0, py0, px0, py1, black);
  draw_line(img, px1, py0, px1, py1, black);
  draw_text(img, (plot.width - text_width(plot.title, scale)) / 2, 14, plot.title, black, scale);
  draw_text(img, (px0 + px1 - text_width(plot.x_label, scale)) / 2, plot.height - 28, plot.x_label, black, scale);
  draw_text(img, 12, (py0 + py1 + text_width(plot.y_label, scale)) / 2, plot.y_label, black, scale, true);

  // Data, clipped to the frame by drawing only inside it.
  Image layer = img;
  for (const auto& g : plot.segments) {
    const double x0 = sx(g.x0), y0 = sy(g.y0), x1 = sx(g.x1), y1 = sy(g.y1);
    draw_line(layer, x0, y0, x1, y1, g.color, g.width);
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (g.arrow && len > 2.0) {
      const double ux = (x1 - x0) / len, uy = (y1 - y0) / len, h = std::min(8.0, 0.4 * len);
      draw_line(layer, x1, y1, x1 - h * (ux - 0.5 * uy), y1 - h * (uy + 0.5 * ux), g.color, g.width);
      draw_line(layer, x1, y1, x1 - h * (ux + 0.5 * uy), y1 - h * (uy - 0.5 * ux), g.color, g.width);
    }
  }
  for (const auto& s : plot.series) {
    bool have = false;
    double lx = 0, ly = 0;
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if ((plot.log_x && !(s.x[k] > 0.0)) || !std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        have = false;
        continue;
      }
      const double x = sx(s.x[k]), y = sy(s.y[k]);
      if (have && s.line_width > 0) draw_line(layer, lx, ly, x, y, s.color, s.line_width);
      if (s.markers) fill_rect(layer, static_cast<int>(x) - 3, static_cast<int>(y) - 3, static_cast<int>(x) + 3, static_cast<int>(y) + 3, s.color);
      have = true;
      lx = x;
      ly = y;
    }
  }
  for (int y = py0 + 1; y < py1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width);
    for (int x = px0 + 1; x < px1; ++x)
      for (int c = 0; c < 3; ++c) img.rgb[3 * (row + static_cast<std::size_t>(x)) + static_cast<std::size_t>(c)] = layer.rgb[3 * (row + static_cast<std::size_t>(x)) + static_cast<std::size_t>(c)];
  }
  // Legend, top left inside the frame, on a white box.
  int entries = 0, widest = 0;
  for (const auto& s : plot.series)
    if (!s.label.empty()) {
      ++entries;
      widest = std::max(widest, text_width(s.label, scale));
    }
  if (entries > 0) {
    const int bx1 = px0 + 48 + widest, by1 = py0 + 8 + 20 * entries;
    fill_rect(img, px0 + 4, py0 + 4, bx1, by1, {255, 255, 255});
    draw_line(img, px0 + 4, py0 + 4, bx1, py0 + 4, grid);
    draw_line(img, px0 + 4, by1, bx1, by1, grid);
    draw_line(img, px0 + 4, py0 + 4, px0 + 4, by1, grid);
    draw_line(img, bx1, py0 + 4, bx1, by1, grid);
  }
  int ly = py0 + 10;
  for (const auto& s : plot.series) {
    if (s.label.empty()) continue;
    fill_rect(img, px0 + 10, ly + 4, px0 + 34, ly + 8, s.color);
    draw_text(img, px0 + 42, ly, s.label, black, scale);
    ly += 20;
  }
  if (no_data) draw_text(img, (px0 + px1 - text_width("no data", scale)) / 2, (py0 + py1) / 2, "no data", black, scale);
  return img;
}

}  // namespace ballast::io::report
