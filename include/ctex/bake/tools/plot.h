// SPDX-License-Identifier: MIT
// A small raster plotter for the baker's pictures (ctex-bake report): anti-aliased lines and
// discs, filled boxes, text in a built-in 5 x 7 bitmap font, and axes with "nice" ticks, labels
// and a legend. No dependency beyond RgbaImage; the report writes the canvases with WriteImage.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ctex/bake/image.h"

namespace ctex::bake::plot {

/// An 8-bit straight-alpha colour.
struct Colour {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// Colour with its alpha multiplied by `alpha` in [0, 1].
Colour WithAlpha(Colour c, float alpha);

/// The i-th colour of a qualitative palette of 10 distinguishable colours (cycles).
Colour CategoryColour(int i);

/// Text placement relative to the anchor point.
enum class Align { kLeft, kCentre, kRight };

/// The built-in font: glyphs 5 x 7 (plus 2 rows of descender) in a 6 x 11 cell at scale 1.
inline constexpr int kGlyphAdvance = 6;
inline constexpr int kLineHeight = 11;

/// Width in pixels of `text` drawn at integer `scale` >= 1 (characters outside printable ASCII
/// draw as '?').
int TextWidth(std::string_view text, int scale);

/// A canvas over an RgbaImage; every drawing call clips to the image and blends (source over).
/// Coordinates are pixels, (0, 0) the top-left corner of the top-left pixel, y down.
class Canvas {
 public:
  Canvas(int width, int height, Colour background);

  int width() const { return image_.width; }
  int height() const { return image_.height; }
  const RgbaImage& image() const { return image_; }
  RgbaImage& image() { return image_; }

  /// Blends `c` into pixel (x, y) with extra coverage `coverage` in [0, 1]; outside: ignored.
  void Blend(int x, int y, Colour c, float coverage = 1.0f);
  /// Fills [x0, x1) x [y0, y1), with fractional edges anti-aliased.
  void FillRect(float x0, float y0, float x1, float y1, Colour c);
  /// A 1-pixel-wide (or `width`) rectangle outline just inside [x0, x1) x [y0, y1).
  void StrokeRect(float x0, float y0, float x1, float y1, Colour c, float width = 1.0f);
  /// An anti-aliased line segment of `width` pixels with round caps.
  void Line(float x0, float y0, float x1, float y1, Colour c, float width = 1.0f);
  /// An anti-aliased filled disc.
  void Disc(float cx, float cy, float radius, Colour c);
  /// An anti-aliased ring of `width` pixels at `radius`.
  void Ring(float cx, float cy, float radius, Colour c, float width = 1.0f);
  /// Draws `text` with its top at `y` and `x` as `align` says; `vertical` turns it 90 degrees
  /// counter-clockwise (reading upwards) about the anchor, for y-axis labels: then `x` is the
  /// left edge and `y` the anchor along the text. Returns the text's width in pixels.
  int Text(float x, float y, std::string_view text, Colour c, int scale = 1,
           Align align = Align::kLeft, bool vertical = false);
  /// Draws `source` scaled into the box [x, x + w) x [y, y + h) (box filter when shrinking,
  /// nearest when enlarging), blending by its alpha.
  void Blit(const RgbaImage& source, int x, int y, int w, int h);

 private:
  RgbaImage image_;
};

/// About `target` round tick values covering [low, high] (steps of 1, 2 or 5 times a power of
/// ten), ascending; at least two values when low < high.
std::vector<double> NiceTicks(double low, double high, int target);

/// `value` printed with as many decimals as `step` needs (no trailing noise like 0.30000004).
std::string FormatTick(double value, double step);

/// A legend entry: a line sample, a dot, a ring or a filled box.
struct LegendEntry {
  enum class Kind { kLine, kDot, kRing, kBox };
  std::string label;
  Colour colour;
  Kind kind = Kind::kLine;
};

/// Data axes drawn in a box of the canvas: maps data coordinates to pixels and draws the frame,
/// grid, ticks with numbers, labels, title and a legend.
class Axes {
 public:
  /// `x`, `y`, `w`, `h`: the plotting area in pixels (ticks and labels go outside it).
  /// [x_low, x_high] x [y_low, y_high] are the data ranges shown, x_low at the left and y_low at
  /// the bottom (a reversed range flips the axis, e.g. matrix rows downwards).
  Axes(Canvas* canvas, int x, int y, int w, int h, double x_low, double x_high, double y_low,
       double y_high);

  float X(double value) const;
  float Y(double value) const;
  int left() const { return x_; }
  int top() const { return y_; }
  int right() const { return x_ + w_; }
  int bottom() const { return y_ + h_; }

  /// Frame, light grid, ticks and tick numbers (integer ticks only when `integer_x`), the axis
  /// labels and the title above the box. `text_scale` is the font scale of numbers and labels;
  /// `grid` false leaves the inside of the box alone (for images).
  void Draw(const std::string& x_label, const std::string& y_label, const std::string& title,
            bool integer_x = false, int text_scale = 2, bool grid = true);
  /// A polyline through (xs[i], ys[i]), clipped to the plotting area, with a dot at each point
  /// when `dot_radius` > 0.
  void Polyline(const std::vector<double>& xs, const std::vector<double>& ys, Colour c,
                float width = 2.0f, float dot_radius = 0.0f);
  /// A legend box in the top-right corner of the plotting area (or top-left with `left`).
  void Legend(const std::vector<LegendEntry>& entries, int text_scale = 2, bool left = false);

 private:
  Canvas* canvas_;
  int x_, y_, w_, h_;
  double x_low_, x_high_, y_low_, y_high_;
};

}  // namespace ctex::bake::plot
