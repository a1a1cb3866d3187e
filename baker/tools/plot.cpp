// SPDX-License-Identifier: MIT
#include "ctex/bake/tools/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ctex::bake::plot {
namespace {

// The font: printable ASCII 32..126, each glyph 9 rows of 5 bits (bit 4 = leftmost column);
// rows 0..6 hold capitals and x-height letters, rows 7..8 the descenders of g, j, p, q, y.
constexpr std::uint8_t kFont[95][9] = {
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00},              // space
    {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04},              // !
    {0x0A, 0x0A, 0x00, 0x00, 0x00, 0x00, 0x00},              // "
    {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A},              // #
    {0x04, 0x0F, 0x14, 0x0E, 0x05, 0x1E, 0x04},              // $
    {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03},              // %
    {0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D},              // &
    {0x04, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00},              // '
    {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02},              // (
    {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08},              // )
    {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00},              // *
    {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00},              // +
    {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08},              // ,
    {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00},              // -
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C},              // .
    {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00},              // /
    {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E},              // 0
    {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},              // 1
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F},              // 2
    {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},              // 3
    {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02},              // 4
    {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},              // 5
    {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E},              // 6
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},              // 7
    {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E},              // 8
    {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C},              // 9
    {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00},              // :
    {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x04, 0x08},              // ;
    {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02},              // <
    {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00},              // =
    {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08},              // >
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04},              // ?
    {0x0E, 0x11, 0x01, 0x0D, 0x15, 0x15, 0x0E},              // @
    {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11},              // A
    {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E},              // B
    {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E},              // C
    {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C},              // D
    {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F},              // E
    {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10},              // F
    {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F},              // G
    {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11},              // H
    {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E},              // I
    {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C},              // J
    {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11},              // K
    {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F},              // L
    {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11},              // M
    {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11},              // N
    {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E},              // O
    {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10},              // P
    {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D},              // Q
    {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11},              // R
    {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E},              // S
    {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04},              // T
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E},              // U
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04},              // V
    {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A},              // W
    {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11},              // X
    {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04},              // Y
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F},              // Z
    {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E},              // [
    {0x00, 0x10, 0x08, 0x04, 0x02, 0x01, 0x00},              // backslash
    {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E},              // ]
    {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00},              // ^
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F},              // _
    {0x08, 0x04, 0x02, 0x00, 0x00, 0x00, 0x00},              // `
    {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F},              // a
    {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E},              // b
    {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E},              // c
    {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F},              // d
    {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E},              // e
    {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08},              // f
    {0x00, 0x00, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E},  // g
    {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11},              // h
    {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E},              // i
    {0x02, 0x00, 0x06, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C},  // j
    {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12},              // k
    {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E},              // l
    {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11},              // m
    {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11},              // n
    {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E},              // o
    {0x00, 0x00, 0x1E, 0x11, 0x11, 0x11, 0x1E, 0x10, 0x10},  // p
    {0x00, 0x00, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x01},  // q
    {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10},              // r
    {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E},              // s
    {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06},              // t
    {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D},              // u
    {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04},              // v
    {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A},              // w
    {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11},              // x
    {0x00, 0x00, 0x11, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E},  // y
    {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F},              // z
    {0x02, 0x04, 0x04, 0x08, 0x04, 0x04, 0x02},              // {
    {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04},              // |
    {0x08, 0x04, 0x04, 0x02, 0x04, 0x04, 0x08},              // }
    {0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00},              // ~
};

const std::uint8_t* Glyph(char ch) {
  const int code = static_cast<unsigned char>(ch);
  if (code < 32 || code > 126) return kFont['?' - 32];
  return kFont[code - 32];
}

float Clamp01(float v) {
  return std::clamp(v, 0.0f, 1.0f);
}

// Coverage of a pixel [p, p + 1) by the interval [a, b).
float Overlap(float p, float a, float b) {
  return Clamp01(std::min(p + 1.0f, b) - std::max(p, a));
}

}  // namespace

Colour WithAlpha(Colour c, float alpha) {
  c.a = std::uint8_t(std::lround(c.a * Clamp01(alpha)));
  return c;
}

Colour CategoryColour(int i) {
  // Tableau-like qualitative colours, readable on white.
  static const Colour kColours[10] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return kColours[((i % 10) + 10) % 10];
}

int TextWidth(std::string_view text, int scale) {
  if (text.empty()) return 0;
  return (int(text.size()) * kGlyphAdvance - 1) * std::max(1, scale);
}

Canvas::Canvas(int width, int height, Colour background) : image_(width, height) {
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image_.At(x, y);
      p[0] = background.r, p[1] = background.g, p[2] = background.b, p[3] = background.a;
    }
  }
}

void Canvas::Blend(int x, int y, Colour c, float coverage) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
  const float a = Clamp01(coverage) * c.a / 255.0f;
  if (a <= 0.0f) return;
  std::uint8_t* p = image_.At(x, y);
  const float dst_a = p[3] / 255.0f;
  const float out_a = a + dst_a * (1.0f - a);
  const std::uint8_t src[3] = {c.r, c.g, c.b};
  for (int k = 0; k < 3; ++k) {
    const float v = (src[k] * a + p[k] * dst_a * (1.0f - a)) / std::max(out_a, 1e-6f);
    p[k] = std::uint8_t(std::lround(std::clamp(v, 0.0f, 255.0f)));
  }
  p[3] = std::uint8_t(std::lround(out_a * 255.0f));
}

void Canvas::FillRect(float x0, float y0, float x1, float y1, Colour c) {
  if (x1 < x0) std::swap(x0, x1);
  if (y1 < y0) std::swap(y0, y1);
  const int ix0 = std::max(0, int(std::floor(x0))), ix1 = std::min(width(), int(std::ceil(x1)));
  const int iy0 = std::max(0, int(std::floor(y0))), iy1 = std::min(height(), int(std::ceil(y1)));
  for (int y = iy0; y < iy1; ++y) {
    const float cy = Overlap(float(y), y0, y1);
    for (int x = ix0; x < ix1; ++x) Blend(x, y, c, cy * Overlap(float(x), x0, x1));
  }
}

void Canvas::StrokeRect(float x0, float y0, float x1, float y1, Colour c, float width) {
  FillRect(x0, y0, x1, y0 + width, c);
  FillRect(x0, y1 - width, x1, y1, c);
  FillRect(x0, y0 + width, x0 + width, y1 - width, c);
  FillRect(x1 - width, y0 + width, x1, y1 - width, c);
}

void Canvas::Line(float x0, float y0, float x1, float y1, Colour c, float width) {
  const float half = std::max(width, 0.5f) * 0.5f;
  const int ix0 = std::max(0, int(std::floor(std::min(x0, x1) - half - 1)));
  const int ix1 = std::min(this->width() - 1, int(std::ceil(std::max(x0, x1) + half + 1)));
  const int iy0 = std::max(0, int(std::floor(std::min(y0, y1) - half - 1)));
  const int iy1 = std::min(height() - 1, int(std::ceil(std::max(y0, y1) + half + 1)));
  const float dx = x1 - x0, dy = y1 - y0;
  const float length2 = dx * dx + dy * dy;
  // Thin lines keep their brightness by coverage = width instead of widening.
  const float intensity = width < 1.0f ? width : 1.0f;
  const float radius = std::max(half, 0.5f);
  for (int y = iy0; y <= iy1; ++y) {
    for (int x = ix0; x <= ix1; ++x) {
      const float px = x + 0.5f, py = y + 0.5f;
      float t = length2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / length2 : 0.0f;
      t = Clamp01(t);
      const float ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
      const float d = std::sqrt(ex * ex + ey * ey);
      const float coverage = Clamp01(radius + 0.5f - d);
      if (coverage > 0) Blend(x, y, c, coverage * intensity);
    }
  }
}

void Canvas::Disc(float cx, float cy, float radius, Colour c) {
  const int ix0 = std::max(0, int(std::floor(cx - radius - 1)));
  const int ix1 = std::min(width() - 1, int(std::ceil(cx + radius + 1)));
  const int iy0 = std::max(0, int(std::floor(cy - radius - 1)));
  const int iy1 = std::min(height() - 1, int(std::ceil(cy + radius + 1)));
  for (int y = iy0; y <= iy1; ++y) {
    for (int x = ix0; x <= ix1; ++x) {
      const float d = std::hypot(x + 0.5f - cx, y + 0.5f - cy);
      const float coverage = Clamp01(radius + 0.5f - d);
      if (coverage > 0) Blend(x, y, c, coverage);
    }
  }
}

void Canvas::Ring(float cx, float cy, float radius, Colour c, float width) {
  const float outer = radius + width * 0.5f;
  const int ix0 = std::max(0, int(std::floor(cx - outer - 1)));
  const int ix1 = std::min(this->width() - 1, int(std::ceil(cx + outer + 1)));
  const int iy0 = std::max(0, int(std::floor(cy - outer - 1)));
  const int iy1 = std::min(height() - 1, int(std::ceil(cy + outer + 1)));
  for (int y = iy0; y <= iy1; ++y) {
    for (int x = ix0; x <= ix1; ++x) {
      const float d = std::fabs(std::hypot(x + 0.5f - cx, y + 0.5f - cy) - radius);
      const float coverage = Clamp01(width * 0.5f + 0.5f - d);
      if (coverage > 0) Blend(x, y, c, coverage);
    }
  }
}

int Canvas::Text(float x, float y, std::string_view text, Colour c, int scale, Align align,
                 bool vertical) {
  scale = std::max(1, scale);
  const int w = TextWidth(text, scale);
  float start = vertical ? y : x;
  if (align == Align::kCentre) start += vertical ? w / 2.0f : -w / 2.0f;
  if (align == Align::kRight) start += vertical ? w : -w;
  const int ox = int(std::lround(vertical ? x : start));
  const int oy = int(std::lround(vertical ? start : y));
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::uint8_t* glyph = Glyph(text[i]);
    for (int row = 0; row < 9; ++row) {
      for (int col = 0; col < 5; ++col) {
        if (!(glyph[row] & (0x10 >> col))) continue;
        // Glyph pixel (u, v) in text space: u along the text, v down the line.
        const int u = int(i) * kGlyphAdvance + col;
        for (int sy = 0; sy < scale; ++sy) {
          for (int sx = 0; sx < scale; ++sx) {
            const int tu = u * scale + sx, tv = row * scale + sy;
            if (vertical) {
              Blend(ox + tv, oy - tu - 1, c);
            } else {
              Blend(ox + tu, oy + tv, c);
            }
          }
        }
      }
    }
  }
  return w;
}

void Canvas::Blit(const RgbaImage& source, int x, int y, int w, int h) {
  if (source.width <= 0 || source.height <= 0 || w <= 0 || h <= 0) return;
  const double fx = double(source.width) / w, fy = double(source.height) / h;
  for (int ty = 0; ty < h; ++ty) {
    const int sy0 = int(ty * fy), sy1 = std::max(sy0 + 1, int((ty + 1) * fy));
    for (int tx = 0; tx < w; ++tx) {
      const int sx0 = int(tx * fx), sx1 = std::max(sx0 + 1, int((tx + 1) * fx));
      double sum[4] = {0, 0, 0, 0};
      int count = 0;
      for (int sy = sy0; sy < std::min(sy1, source.height); ++sy) {
        for (int sx = sx0; sx < std::min(sx1, source.width); ++sx) {
          const std::uint8_t* p = source.At(sx, sy);
          const double a = p[3];
          for (int k = 0; k < 3; ++k) sum[k] += p[k] * a;
          sum[3] += a;
          ++count;
        }
      }
      if (count == 0 || sum[3] <= 0) continue;
      const Colour c{
          std::uint8_t(std::lround(sum[0] / sum[3])), std::uint8_t(std::lround(sum[1] / sum[3])),
          std::uint8_t(std::lround(sum[2] / sum[3])), std::uint8_t(std::lround(sum[3] / count))};
      Blend(x + tx, y + ty, c);
    }
  }
}

std::vector<double> NiceTicks(double low, double high, int target) {
  if (!(high > low)) return {low};
  const double raw = (high - low) / std::max(1, target);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = std::ceil(low / step - 1e-9) * step;
  for (double v = first; v <= high + step * 1e-9; v += step) {
    ticks.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  }
  if (ticks.size() < 2) ticks = {low, high};
  return ticks;
}

std::string FormatTick(double value, double step) {
  int decimals = 0;
  step = std::fabs(step);
  while (decimals < 6 && step > 0 &&
         std::fabs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) >
             1e-6) {
    ++decimals;
  }
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

Axes::Axes(Canvas* canvas, int x, int y, int w, int h, double x_low, double x_high, double y_low,
           double y_high)
    : canvas_(canvas),
      x_(x),
      y_(y),
      w_(w),
      h_(h),
      x_low_(x_low),
      x_high_(x_high != x_low ? x_high : x_low + 1),
      y_low_(y_low),
      y_high_(y_high != y_low ? y_high : y_low + 1) {}

float Axes::X(double value) const {
  return float(x_ + (value - x_low_) / (x_high_ - x_low_) * w_);
}

float Axes::Y(double value) const {
  return float(y_ + h_ - (value - y_low_) / (y_high_ - y_low_) * h_);
}

void Axes::Draw(const std::string& x_label, const std::string& y_label, const std::string& title,
                bool integer_x, int text_scale, bool grid) {
  const Colour kGrid{225, 225, 225}, kInk{40, 40, 40};
  const int tick = 5;
  std::vector<double> xticks =
      NiceTicks(std::min(x_low_, x_high_), std::max(x_low_, x_high_), std::max(2, w_ / 90));
  if (integer_x && std::fabs(x_high_ - x_low_) <= 12) {
    xticks.clear();
    for (double v = std::ceil(std::min(x_low_, x_high_)); v <= std::max(x_low_, x_high_); v += 1) {
      xticks.push_back(v);
    }
  } else if (integer_x) {
    std::vector<double> ints;
    for (double v : xticks) {
      if (std::fabs(v - std::round(v)) < 1e-9) ints.push_back(v);
    }
    xticks = ints;
  }
  const std::vector<double> yticks =
      NiceTicks(std::min(y_low_, y_high_), std::max(y_low_, y_high_), std::max(2, h_ / 60));
  const double xstep = xticks.size() > 1 ? xticks[1] - xticks[0] : 1.0;
  const double ystep = yticks.size() > 1 ? yticks[1] - yticks[0] : 1.0;
  for (double v : xticks) {
    const float px = std::round(X(v)) + 0.5f;
    if (grid) canvas_->Line(px, float(y_), px, float(y_ + h_), kGrid, 1.0f);
  }
  for (double v : yticks) {
    const float py = std::round(Y(v)) + 0.5f;
    if (grid) canvas_->Line(float(x_), py, float(x_ + w_), py, kGrid, 1.0f);
  }
  canvas_->StrokeRect(float(x_) - 1, float(y_) - 1, float(x_ + w_ + 1), float(y_ + h_ + 1), kInk);
  const int text_h = 7 * text_scale;
  int widest_y = 0;
  for (double v : xticks) {
    const float px = std::round(X(v)) + 0.5f;
    canvas_->Line(px, float(y_ + h_ + 1), px, float(y_ + h_ + 1 + tick), kInk, 1.0f);
    canvas_->Text(px, float(y_ + h_ + tick + 5), FormatTick(v, integer_x ? 1.0 : xstep), kInk,
                  text_scale, Align::kCentre);
  }
  for (double v : yticks) {
    const float py = std::round(Y(v)) + 0.5f;
    canvas_->Line(float(x_ - 1 - tick), py, float(x_ - 1), py, kInk, 1.0f);
    const std::string label = FormatTick(v, ystep);
    widest_y = std::max(widest_y, TextWidth(label, text_scale));
    canvas_->Text(float(x_ - tick - 5), py - text_h / 2.0f, label, kInk, text_scale, Align::kRight);
  }
  if (!x_label.empty()) {
    canvas_->Text(x_ + w_ / 2.0f, float(y_ + h_ + tick + 5 + text_h + 8), x_label, kInk, text_scale,
                  Align::kCentre);
  }
  if (!y_label.empty()) {
    canvas_->Text(float(x_ - tick - 5 - widest_y - 8 - 9 * text_scale), y_ + h_ / 2.0f, y_label,
                  kInk, text_scale, Align::kCentre, true);
  }
  if (!title.empty()) {
    const int title_scale = TextWidth(title, text_scale + 1) <= w_ ? text_scale + 1 : text_scale;
    canvas_->Text(x_ + w_ / 2.0f, float(y_ - 10 - 7 * title_scale), title, kInk, title_scale,
                  Align::kCentre);
  }
}

void Axes::Polyline(const std::vector<double>& xs, const std::vector<double>& ys, Colour c,
                    float width, float dot_radius) {
  const std::size_t n = std::min(xs.size(), ys.size());
  auto inside = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && x >= std::min(x_low_, x_high_) - 1e-9 &&
           x <= std::max(x_low_, x_high_) + 1e-9 && y >= std::min(y_low_, y_high_) - 1e-9 &&
           y <= std::max(y_low_, y_high_) + 1e-9;
  };
  for (std::size_t i = 1; i < n; ++i) {
    if (inside(xs[i - 1], ys[i - 1]) && inside(xs[i], ys[i])) {
      canvas_->Line(X(xs[i - 1]), Y(ys[i - 1]), X(xs[i]), Y(ys[i]), c, width);
    }
  }
  if (dot_radius > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (inside(xs[i], ys[i])) canvas_->Disc(X(xs[i]), Y(ys[i]), dot_radius, c);
    }
  }
}

void Axes::Legend(const std::vector<LegendEntry>& entries, int text_scale, bool left) {
  if (entries.empty()) return;
  const int row = 7 * text_scale + 8, sample = 28, pad = 8;
  int widest = 0;
  for (const auto& e : entries) widest = std::max(widest, TextWidth(e.label, text_scale));
  const int w = pad + sample + 8 + widest + pad;
  const int h = pad + int(entries.size()) * row - 8 + pad;
  const int x0 = left ? x_ + 10 : x_ + w_ - 10 - w;
  const int y0 = y_ + 10;
  canvas_->FillRect(float(x0), float(y0), float(x0 + w), float(y0 + h), {255, 255, 255, 235});
  canvas_->StrokeRect(float(x0), float(y0), float(x0 + w), float(y0 + h), {150, 150, 150});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const float ty = float(y0 + pad + int(i) * row);
    const float cy = ty + 3.5f * text_scale;
    const float sx = float(x0 + pad);
    switch (e.kind) {
      case LegendEntry::Kind::kLine:
        canvas_->Line(sx, cy, sx + sample, cy, e.colour, 2.5f);
        canvas_->Disc(sx + sample / 2.0f, cy, 3.5f, e.colour);
        break;
      case LegendEntry::Kind::kDot:
        canvas_->Disc(sx + sample / 2.0f, cy, 5.0f, e.colour);
        break;
      case LegendEntry::Kind::kRing:
        canvas_->Ring(sx + sample / 2.0f, cy, 6.0f, e.colour, 2.0f);
        break;
      case LegendEntry::Kind::kBox:
        canvas_->FillRect(sx + 4, cy - 6, sx + sample - 4, cy + 6, e.colour);
        break;
    }
    canvas_->Text(sx + sample + 8, ty, e.label, {40, 40, 40}, text_scale);
  }
}

}  // namespace ctex::bake::plot
