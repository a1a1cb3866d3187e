// SPDX-License-Identifier: MIT
// ctex-bake report: the paper's figures for a baked asset, and an index.html (report.h).
#include "ctex/bake/tools/report.h"
#include "ctex/bake/tools/render_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/npy.h"
#include "ctex/bake/path_tables.h"

namespace ctex::bake {
namespace fs = std::filesystem;
using plot::Align;
using plot::Axes;
using plot::Canvas;
using plot::Colour;
using plot::LegendEntry;

namespace {

const Colour kWhite{255, 255, 255}, kInk{40, 40, 40}, kMuted{110, 110, 110};

std::string MetricUnits(Metric metric) {
  switch (metric) {
    case Metric::kL2:
      return "L2 distance (luminance)";
    case Metric::kCorrelation:
      return "correlation distance (1 - c) / 2";
    case Metric::kHausdorff:
      return "Hausdorff distance (working pixels)";
  }
  return "distance";
}

// `value` with `decimals` decimals, or as %g when `decimals` < 0.
std::string Fixed(double value, int decimals) {
  char buffer[64];
  if (decimals < 0) {
    std::snprintf(buffer, sizeof buffer, "%g", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  }
  return buffer;
}

std::string Cost(float cost) {
  if (!std::isfinite(cost)) return "n/a";
  return Fixed(cost, cost >= 100 ? 1 : cost >= 10 ? 2 : 3);
}

// The N x N matrix for Figure 3: from a .npy or recomputed from the source frames.
Eigen::MatrixXf HeatMatrix(const OpenedAsset& asset, SourceFrames& sources,
                           const ReportOptions& options, ProgressSink* progress,
                           std::string* provenance) {
  const AssetContents& a = asset.contents;
  const int n = int(a.frames.size());
  if (!options.distances_npy.empty()) {
    Eigen::MatrixXf d = ReadNpy(options.distances_npy);
    if (d.rows() != n || d.cols() != n) {
      throw Error(options.distances_npy + ": is " + std::to_string(d.rows()) + "x" +
                  std::to_string(d.cols()) + ", the asset has " + std::to_string(n) + " frames");
    }
    *provenance = "read from " + options.distances_npy;
    return d;
  }
  std::vector<ClipSource> clips;
  for (const ClipInfo& clip : a.clips) {
    ClipSource source{clip.name, clip.origin, {}, {}};
    for (int i = clip.first_frame; i < clip.first_frame + clip.frame_count; ++i) {
      source.frames.push_back({sources.Resolve(i), a.frames[i].subimage});
    }
    clips.push_back(std::move(source));
  }
  const FrameSet set = LoadFrameSet(clips, a.load_options, progress);
  if (set.FrameCount() != n) {
    throw Error(asset.path + ": the source frames load as " + std::to_string(set.FrameCount()) +
                " frames, the asset has " + std::to_string(n));
  }
  DistanceOptions distance;
  distance.metric = a.metric;
  distance.canny.sigma = a.canny_sigma;
  // Assets before format 3 did not record it; on was the default.
  distance.silhouette_edges = a.silhouette_edges.value_or(true);
  *provenance = std::string("recomputed from the source frames (") + MetricName(a.metric) +
                ", the asset's load options and Canny sigma, silhouette edges " +
                (distance.silhouette_edges ? "on" : "off") +
                (a.silhouette_edges ? ")" : " as the default: the asset does not record it)");
  return ComputeDistances(set, distance, progress);
}

// Figure 3: the heat map with frame axes, clip boundaries and a colour bar.
void DrawHeatMapFigure(const RgbaImage& heat, const Eigen::MatrixXf& d, const AssetContents& a,
                       const std::string& out) {
  // The colour bar: the heat map's own ramp, top = the largest entry.
  RgbaImage bar(1, 256);
  for (int y = 0; y < 256; ++y) {
    HeatMapColour(float(255 - y) / 255.0f, bar.At(0, y));
    bar.At(0, y)[3] = 255;
  }
  const int n = int(d.rows());
  const int size = 640, x0 = 130, y0 = 130;
  Canvas canvas(size + 330, size + 205, kWhite);
  canvas.Blit(heat, x0, y0, size, size);
  Axes axes(&canvas, x0, y0, size, size, 0, n, n, 0);
  // Clip boundaries and names.
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    const ClipInfo& clip = a.clips[c];
    if (c > 0) {
      const float p = axes.X(clip.first_frame);
      canvas.Line(p, float(y0), p, float(y0 + size), {255, 255, 255, 150}, 1.0f);
      const float q = axes.Y(clip.first_frame);
      canvas.Line(float(x0), q, float(x0 + size), q, {255, 255, 255, 150}, 1.0f);
    }
    const float mid = axes.X(clip.first_frame + clip.frame_count / 2.0);
    const float span = axes.X(clip.first_frame + clip.frame_count) - axes.X(clip.first_frame);
    const int scale = plot::TextWidth(clip.name, 2) <= span - 4 ? 2 : 1;
    if (plot::TextWidth(clip.name, scale) <= span - 2) {
      canvas.Text(mid, float(y0 - 22), clip.name, plot::CategoryColour(int(c)), scale,
                  Align::kCentre);
    }
  }
  axes.Draw("frame j", "frame i", "", false, 2, false);
  canvas.Text(x0 + size / 2.0f, 28, "Frame distances D(i, j), " + std::to_string(n) + " frames",
              kInk, 3, Align::kCentre);
  canvas.Text(x0 + size / 2.0f, 62, MetricUnits(a.metric) + "; dark = similar", kMuted, 2,
              Align::kCentre);
  // Colour bar: the same ramp, bottom = 0, top = the largest finite entry.
  float top = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (std::isfinite(d.data()[i])) top = std::max(top, d.data()[i]);
  }
  if (top <= 0) top = 1;
  const int bx = x0 + size + 40, bw = 26;
  canvas.Blit(bar, bx, y0, bw, size);
  canvas.StrokeRect(float(bx) - 1, float(y0) - 1, float(bx + bw + 1), float(y0 + size + 1), kInk);
  const std::vector<double> ticks = plot::NiceTicks(0, top, 8);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  int widest = 0;
  for (double v : ticks) {
    if (v > top + 1e-9) continue;
    const float py = float(y0 + size - v / top * size);
    canvas.Line(float(bx + bw + 1), py, float(bx + bw + 7), py, kInk, 1.0f);
    widest = std::max(widest,
                      canvas.Text(float(bx + bw + 11), py - 7, plot::FormatTick(v, step), kInk, 2));
  }
  canvas.Text(float(bx + bw + 22 + widest), y0 + size / 2.0f, MetricUnits(a.metric), kInk, 2,
              Align::kCentre, true);
  WriteImage(out, canvas.image(), false);
}

void DrawResidualVariance(const AssetContents& a, const std::string& out) {
  const int pw = 480, ph = 340, top = 110;
  Canvas canvas(2 * pw + 260, ph + 200, kWhite);
  float y_max = 0.0f;
  for (float v : a.residual_variance) y_max = std::max(y_max, v);
  for (float v : a.residual_variance_isomap) y_max = std::max(y_max, v);
  y_max = std::max(0.05f, y_max * 1.08f);
  canvas.Text(canvas.width() / 2.0f, 24, "Residual variance against embedding dimension", kInk, 3,
              Align::kCentre);
  struct Panel {
    const std::vector<float>* values;
    std::string title;
    Colour colour;
    bool chosen;
  };
  const Panel panels[2] = {
      {&a.residual_variance_isomap, "Isomap (t = 0, k = " + std::to_string(a.k_used) + ")",
       plot::CategoryColour(0), false},
      {&a.residual_variance,
       "ST-Isomap (t = " + std::to_string(a.graph_options.temporal) + ", c = " +
           Fixed(a.graph_options.temporal_factor, -1) + ", k = " + std::to_string(a.k_used) + ")",
       plot::CategoryColour(1), true}};
  for (int p = 0; p < 2; ++p) {
    const Panel& panel = panels[p];
    Axes axes(&canvas, 110 + p * (pw + 130), top, pw, ph, 0.5, 10.5, 0.0, y_max);
    axes.Draw("dimension", "residual variance", "", true, 2);
    canvas.Text(axes.left() + pw / 2.0f, float(top - 26), panel.title, kInk, 2, Align::kCentre);
    if (panel.values->empty()) {
      canvas.Text(axes.left() + pw / 2.0f, top + ph / 2.0f - 7, "not stored", kMuted, 2,
                  Align::kCentre);
      canvas.Text(axes.left() + pw / 2.0f, top + ph / 2.0f + 12, "(baked with --no-isomap-curve)",
                  kMuted, 2, Align::kCentre);
      continue;
    }
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < panel.values->size(); ++i) {
      xs.push_back(double(i + 1));
      ys.push_back((*panel.values)[i]);
    }
    axes.Polyline(xs, ys, panel.colour, 2.5f, 4.5f);
    std::vector<LegendEntry> legend{{"residual variance", panel.colour, LegendEntry::Kind::kLine}};
    if (panel.chosen && a.dimension >= 1 && a.dimension <= int(panel.values->size())) {
      const float cx = axes.X(a.dimension), cy = axes.Y((*panel.values)[a.dimension - 1]);
      for (float y = float(top); y < top + ph; y += 8) {
        canvas.Line(cx, y, cx, std::min(y + 4, float(top + ph)), kMuted, 1.0f);
      }
      canvas.Ring(cx, cy, 9, kInk, 2.0f);
      canvas.Text(
          cx + 12, cy - 24,
          "d = " + std::to_string(a.dimension) + (a.dims_requested ? " (given)" : " (knee)"), kInk,
          2);
      legend.push_back({"chosen dimension", kInk, LegendEntry::Kind::kRing});
    }
    axes.Legend(legend, 2);
  }
  WriteImage(out, canvas.image(), false);
}

void DrawEmbedding(const AssetContents& a, const std::vector<int>& path,
                   const std::vector<int>& keyframes, const std::string& out) {
  const int n = int(a.frames.size());
  const int dims = a.stored_dims;
  auto coord = [&](int i, int k) -> double {
    return k < dims ? a.coordinates[std::size_t(i) * dims + k] : 0.0;
  };
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k)
      lo[k] = std::min(lo[k], coord(i, k)), hi[k] = std::max(hi[k], coord(i, k));
  }
  const int pw = 760, ph = 640, x0 = 130, y0 = 120;
  // Equal units on both axes, 5% padding.
  double span[2] = {std::max(hi[0] - lo[0], 1e-6), std::max(hi[1] - lo[1], 1e-6)};
  const double unit = std::max(span[0] * 1.1 / pw, span[1] * 1.1 / ph);
  const double cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
  Canvas canvas(pw + 200, ph + 230, kWhite);
  Axes axes(&canvas, x0, y0, pw, ph, cx - unit * pw / 2, cx + unit * pw / 2, cy - unit * ph / 2,
            cy + unit * ph / 2);
  axes.Draw("dimension 1", "dimension 2", "", false, 2);
  canvas.Text(canvas.width() / 2.0f, 24, "ST-Isomap embedding and neighbourhood graph", kInk, 3,
              Align::kCentre);
  canvas.Text(canvas.width() / 2.0f, 58,
              "first two of " + std::to_string(a.dimension) + " dimensions; " + std::to_string(n) +
                  " frames, " + std::to_string(a.neighbours.size() / 2) +
                  " edges (k = " + std::to_string(a.k_used) +
                  ", t = " + std::to_string(a.graph_options.temporal) + ")",
              kMuted, 2, Align::kCentre);
  const Colour spatial{120, 120, 120, 60};
  for (int u = 0; u < n; ++u) {
    for (std::uint32_t e = a.offsets[u]; e < a.offsets[u + 1]; ++e) {
      const int v = int(a.neighbours[e]);
      if (v <= u) continue;
      const Colour c =
          a.temporal[e] ? plot::WithAlpha(plot::CategoryColour(a.frames[u].clip), 0.45f) : spatial;
      canvas.Line(axes.X(coord(u, 0)), axes.Y(coord(u, 1)), axes.X(coord(v, 0)),
                  axes.Y(coord(v, 1)), c, 1.0f);
    }
  }
  for (int i = 0; i < n; ++i) {
    canvas.Disc(axes.X(coord(i, 0)), axes.Y(coord(i, 1)), 3.5f,
                plot::CategoryColour(a.frames[i].clip));
  }
  std::vector<LegendEntry> legend;
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    legend.push_back({a.clips[c].name, plot::CategoryColour(int(c)), LegendEntry::Kind::kDot});
  }
  legend.push_back(
      {"temporal edge", plot::WithAlpha(plot::CategoryColour(0), 0.6f), LegendEntry::Kind::kLine});
  legend.push_back({"spatial edge", {120, 120, 120, 140}, LegendEntry::Kind::kLine});
  if (path.size() > 1) {
    std::vector<double> xs, ys;
    for (int f : path) xs.push_back(coord(f, 0)), ys.push_back(coord(f, 1));
    axes.Polyline(xs, ys, {255, 255, 255, 200}, 5.0f);
    axes.Polyline(xs, ys, {0, 0, 0}, 2.5f, 2.5f);
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
      const int f = keyframes[k];
      const float px = axes.X(coord(f, 0)), py = axes.Y(coord(f, 1));
      canvas.Ring(px, py, 8, {0, 0, 0}, 2.5f);
      const std::string label =
          std::string(1, char('A' + std::min<std::size_t>(k, 25))) + " " + FrameName(a, f);
      canvas.FillRect(px + 10, py - 22, px + 14 + plot::TextWidth(label, 2), py - 4,
                      {255, 255, 255, 210});
      canvas.Text(px + 12, py - 20, label, {0, 0, 0}, 2);
    }
    legend.push_back({"path", {0, 0, 0}, LegendEntry::Kind::kLine});
  }
  axes.Legend(legend, 2);
  WriteImage(out, canvas.image(), false);
}

void DrawFilmstrip(const AssetContents& a, SourceFrames& sources, const std::vector<int>& path,
                   const std::vector<int>& keyframes,
                   const std::vector<PathTransition>& transitions, const std::string& out) {
  const FilmstripLayout layout = LayoutFilmstrip(int(path.size()));
  Canvas canvas(layout.width, layout.height, kWhite);
  // One crop for every thumbnail: the union of the frames' boxes, square, 8% margin.
  int bx0 = 1 << 30, by0 = 1 << 30, bx1 = -(1 << 30), by1 = -(1 << 30);
  for (int f : path) {
    const FrameInfo& info = a.frames[f];
    bx0 = std::min(bx0, info.bounds.x0), by0 = std::min(by0, info.bounds.y0);
    bx1 = std::max(bx1, info.bounds.x1), by1 = std::max(by1, info.bounds.y1);
  }
  const double side = std::max(bx1 - bx0, by1 - by0) * 1.16 + 4;
  const double ccx = (bx0 + bx1) / 2.0, ccy = (by0 + by1) / 2.0;
  int counts[3] = {0, 0, 0};
  for (const auto& t : transitions) counts[int(t.quality)]++;
  std::string keys;
  for (int k : keyframes) keys += (keys.empty() ? "" : " -> ") + FrameName(a, k);
  canvas.Text(20, 14, "Path " + keys, kInk, 3);
  canvas.Text(20, 44,
              std::to_string(path.size()) + " frames, " + std::to_string(transitions.size()) +
                  " transitions: " + std::to_string(counts[0]) + " good, " +
                  std::to_string(counts[1]) + " inspect, " + std::to_string(counts[2]) +
                  " abrupt (band: cost D(a, b) of the step into the frame; c: its continuity "
                  "error D(next(a), b))",
              kMuted, 2);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& cell = layout.cells[i];
    const int f = path[i];
    const bool is_key = std::find(keyframes.begin(), keyframes.end(), f) != keyframes.end();
    // Quality band.
    const Colour band = i == 0 ? Colour{150, 150, 150} : QualityColour(transitions[i - 1].quality);
    canvas.FillRect(float(cell.x), float(cell.y), float(cell.x + cell.w),
                    float(cell.y + kFilmstripBand), band);
    canvas.Text(cell.x + cell.w / 2.0f, cell.y + 5.0f,
                i == 0 ? std::string("start") : Cost(transitions[i - 1].cost), kWhite, 2,
                Align::kCentre);
    // Thumbnail: the source frame over its own background.
    const RgbaImage& image = sources.Load(f);
    const Colour bg = sources.Background(f);
    const int thumb = cell.w;
    RgbaImage crop(thumb, thumb);
    for (int y = 0; y < thumb; ++y) {
      for (int x = 0; x < thumb; ++x) {
        const int sx = int(std::floor(ccx - side / 2 + (x + 0.5) * side / thumb));
        const int sy = int(std::floor(ccy - side / 2 + (y + 0.5) * side / thumb));
        std::uint8_t* d = crop.At(x, y);
        const Colour base = bg.a ? bg : Colour{235, 235, 235};
        d[0] = base.r, d[1] = base.g, d[2] = base.b, d[3] = 255;
        if (sx < 0 || sy < 0 || sx >= image.width || sy >= image.height) continue;
        const std::uint8_t* s = image.At(sx, sy);
        const float alpha = s[3] / 255.0f;
        for (int c = 0; c < 3; ++c)
          d[c] = std::uint8_t(std::lround(s[c] * alpha + d[c] * (1 - alpha)));
      }
    }
    const int ty = cell.y + kFilmstripBand;
    canvas.Blit(crop, cell.x, ty, thumb, thumb);
    canvas.StrokeRect(float(cell.x), float(cell.y), float(cell.x + cell.w), float(ty + thumb),
                      is_key ? Colour{0, 0, 0} : Colour{170, 170, 170}, is_key ? 3.0f : 1.0f);
    const std::string name = FrameName(a, f);
    const int scale = plot::TextWidth(name, 2) <= cell.w ? 2 : 1;
    canvas.Text(cell.x + cell.w / 2.0f, float(ty + thumb + 6), name, is_key ? kInk : kMuted, scale,
                Align::kCentre);
    std::string index = std::string("#").append(std::to_string(f));
    if (i > 0) index += "  c " + Cost(transitions[i - 1].continuity);
    canvas.Text(cell.x + cell.w / 2.0f, float(ty + thumb + 24), index, kMuted, 1, Align::kCentre);
  }
  // Legend along the bottom.
  const float ly = float(layout.height - 34);
  float lx = 20;
  const struct {
    TransitionQuality q;
    std::string label;
  } entries[3] = {{TransitionQuality::kGood, "good: cost < " + Cost(a.good_threshold)},
                  {TransitionQuality::kInspect, "inspect"},
                  {TransitionQuality::kAbrupt, "abrupt: cost > " + Cost(a.abrupt_threshold)}};
  for (const auto& e : entries) {
    canvas.FillRect(lx, ly, lx + 28, ly + 16, QualityColour(e.q));
    lx += 36;
    lx += canvas.Text(lx, ly + 1, e.label, kInk, 2) + 30;
  }
  canvas.StrokeRect(lx, ly - 2, lx + 22, ly + 18, {0, 0, 0}, 3.0f);
  canvas.Text(lx + 30, ly + 1, "keyframe", kInk, 2);
  WriteImage(out, canvas.image(), false);
}

// The made steps whose cuts cost most, one row each: a, p (the frame drawn after a, which the
// made frames start from; not shown), m_1 .. m_n, b, every frame placed as the runtime holds it
// across jumps (anchors on one point; for ground anchors each clip's own row), each labelled
// with the cost of the step into it.
constexpr int kMadeStepRows = 48;
constexpr int kMadeThumb = 96;

void DrawMadeSteps(const AssetContents& a, SourceFrames& sources, const std::vector<int>& rows,
                   const std::string& out) {
  // Every drawn or made frame of the rows, as (frame, label) cells; p marked.
  struct Cell {
    int frame;
    std::string label;
    bool reference;
  };
  // The point of each frame held in place: its anchor, on both axes as velocity matching holds
  // it, but for ground anchors at the row its clip draws it on (ClipShift's vertical).
  const std::vector<glm::vec2> shifts = a.ClipShifts();
  auto held = [&](const FrameInfo& f) {
    return glm::vec2(f.anchor.x,
                     a.anchor == AnchorMode::kGround ? -shifts[std::size_t(f.clip)].y : f.anchor.y);
  };
  std::vector<std::vector<Cell>> cells;
  std::size_t widest = 0;
  int bx0 = 1 << 30, by0 = 1 << 30, bx1 = -(1 << 30), by1 = -(1 << 30);
  const std::vector<int> next = NextFrames(a.clips);
  int first_made = int(a.frames.size());
  std::vector<int> first_of;
  for (const MadeStepData& step : a.made_steps) {
    first_of.push_back(first_made);
    first_made += int(step.frames.size());
  }
  for (int r : rows) {
    const MadeStepData& step = a.made_steps[std::size_t(r)];
    std::vector<Cell> row;
    row.push_back({step.from, FrameName(a, step.from), false});
    const int p = next[std::size_t(step.from)];
    if (p >= 0) row.push_back({p, "p (not shown)", true});
    for (std::size_t k = 0; k < step.frames.size(); ++k) {
      std::string label(1, 'm');
      label += std::to_string(k + 1) + "  " + Cost(step.frames[k].cost);
      row.push_back({first_of[std::size_t(r)] + int(k), label, false});
    }
    row.push_back({step.to, FrameName(a, step.to) + "  " + Cost(step.exit_cost), false});
    for (const Cell& c : row) {
      const FrameInfo f = a.ShownFrame(c.frame);
      const glm::vec2 h = held(f);
      bx0 = std::min(bx0, int(std::floor(f.bounds.x0 - h.x)));
      by0 = std::min(by0, int(std::floor(f.bounds.y0 - h.y)));
      bx1 = std::max(bx1, int(std::ceil(f.bounds.x1 - h.x)));
      by1 = std::max(by1, int(std::ceil(f.bounds.y1 - h.y)));
    }
    widest = std::max(widest, row.size());
    cells.push_back(std::move(row));
  }
  const double side = std::max(bx1 - bx0, by1 - by0) * 1.1 + 4;
  const double ccx = (bx0 + bx1) / 2.0, ccy = (by0 + by1) / 2.0;
  const int cell_w = kMadeThumb + 8, row_h = kMadeThumb + 30;
  Canvas canvas(int(widest) * cell_w + 24, int(cells.size()) * row_h + 60, kWhite);
  canvas.Text(12, 12, "Made steps: a, p, made frames, b", kInk, 2);
  for (std::size_t r = 0; r < cells.size(); ++r) {
    for (std::size_t i = 0; i < cells[r].size(); ++i) {
      const Cell& c = cells[r][i];
      const FrameInfo f = a.ShownFrame(c.frame);
      const glm::vec2 h = held(f);
      const RgbaImage& image = sources.Load(c.frame);
      RgbaImage thumb(kMadeThumb, kMadeThumb);
      for (int y = 0; y < kMadeThumb; ++y) {
        for (int x = 0; x < kMadeThumb; ++x) {
          // Thumbnail pixel -> anchor-relative -> the frame's own canvas.
          const double rx = ccx - side / 2 + (x + 0.5) * side / kMadeThumb;
          const double ry = ccy - side / 2 + (y + 0.5) * side / kMadeThumb;
          const int sx = int(std::floor(rx + h.x)), sy = int(std::floor(ry + h.y));
          std::uint8_t* d = thumb.At(x, y);
          const Colour base = c.reference ? Colour{225, 225, 225} : Colour{245, 245, 245};
          d[0] = base.r, d[1] = base.g, d[2] = base.b, d[3] = 255;
          if (sx < 0 || sy < 0 || sx >= image.width || sy >= image.height) continue;
          const std::uint8_t* px = image.At(sx, sy);
          const float alpha = px[3] / 255.0f;
          for (int k = 0; k < 3; ++k)
            d[k] = std::uint8_t(std::lround(px[k] * alpha + d[k] * (1 - alpha)));
        }
      }
      const int x = 12 + int(i) * cell_w, y = 44 + int(r) * row_h;
      canvas.Blit(thumb, x, y, kMadeThumb, kMadeThumb);
      canvas.StrokeRect(float(x), float(y), float(x + kMadeThumb), float(y + kMadeThumb),
                        f.index_in_clip < 0 ? Colour{46, 160, 67} : Colour{170, 170, 170},
                        f.index_in_clip < 0 ? 2.0f : 1.0f);
      canvas.Text(x + kMadeThumb / 2.0f, float(y + kMadeThumb + 6), c.label,
                  c.reference ? kMuted : kInk, 1, Align::kCentre);
    }
  }
  WriteImage(out, canvas.image(), false);
}

std::string Html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

FilmstripLayout LayoutFilmstrip(int frame_count) {
  constexpr int kColumns = 10, kThumb = 120, kGap = 10, kMargin = 20, kTop = 80, kBottom = 60;
  constexpr int kCellHeight = kFilmstripBand + kThumb + 36;
  FilmstripLayout layout;
  const int n = std::max(frame_count, 0);
  const int columns = std::max(1, std::min(n, kColumns));
  const int rows = std::max(1, (n + kColumns - 1) / kColumns);
  for (int i = 0; i < n; ++i) {
    FilmstripLayout::Cell cell;
    cell.x = kMargin + (i % kColumns) * (kThumb + kGap);
    cell.y = kTop + (i / kColumns) * (kCellHeight + kGap);
    cell.w = kThumb;
    cell.h = kFilmstripBand + kThumb;
    layout.cells.push_back(cell);
  }
  layout.width = std::max(2 * kMargin + columns * kThumb + (columns - 1) * kGap, 1000);
  layout.height = kTop + rows * kCellHeight + (rows - 1) * kGap + kBottom;
  return layout;
}

ReportResult WriteReport(const std::string& asset_path, const std::string& out_dir,
                         const ReportOptions& options, ProgressSink* progress) {
  const std::unique_ptr<OpenedAsset> asset = OpenAsset(asset_path);
  const AssetContents& a = asset->contents;
  const int n = int(a.frames.size());
  for (int k : options.keyframes) {
    if (k < 0 || k >= n) throw Error("report: keyframe " + std::to_string(k) + " out of range");
  }
  SourceFrames sources(&a, asset_path, options.frames_root);
  ReportResult result;
  if (options.keyframes.size() >= 2) {
    result.path = PathThrough(asset->view(), options.keyframes, &result.transitions);
  }
  {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec || !fs::is_directory(out_dir)) {
      throw Error(out_dir + ": cannot create the report folder" +
                  (ec ? ": " + ec.message() : std::string()));
    }
  }
  const fs::path dir(out_dir);
  auto file = [&](const char* name) { return (dir / name).string(); };

  std::string provenance;
  if (!options.skip_heat_map) {
    const Eigen::MatrixXf d = HeatMatrix(*asset, sources, options, progress, &provenance);
    const RgbaImage heat = HeatMapImage(d);
    WriteImage(file("distances.png"), heat);
    result.files.push_back(file("distances.png"));
    DrawHeatMapFigure(heat, d, a, file("figure3_distances.png"));
    result.files.push_back(file("figure3_distances.png"));
    result.heat_map_size = int(d.rows());
  }
  DrawResidualVariance(a, file("figure4_residual_variance.png"));
  result.files.push_back(file("figure4_residual_variance.png"));
  DrawEmbedding(a, result.path, options.keyframes, file("figure4_embedding.png"));
  result.files.push_back(file("figure4_embedding.png"));
  if (!result.path.empty()) {
    DrawFilmstrip(a, sources, result.path, options.keyframes, result.transitions,
                  file("figure6_filmstrip.png"));
    result.files.push_back(file("figure6_filmstrip.png"));
  }

  // The made steps whose cuts cost most (by the continuity error D(p, b) they replace).
  std::vector<int> made_rows;
  for (int i = 0; i < int(a.made_steps.size()); ++i) made_rows.push_back(i);
  auto cut_cost = [&](int i) {
    const MadeStepData& step = a.made_steps[std::size_t(i)];
    const long e = FindEdge(a, step.from, step.to);
    return e >= 0 ? a.continuity[std::size_t(e)] : 0.0f;
  };
  std::stable_sort(made_rows.begin(), made_rows.end(),
                   [&](int x, int y) { return cut_cost(x) > cut_cost(y); });
  if (!made_rows.empty() && sources.FromAtlas()) {
    std::vector<int> drawn(
        made_rows.begin(),
        made_rows.begin() +
            std::min<std::ptrdiff_t>(kMadeStepRows, std::ptrdiff_t(made_rows.size())));
    DrawMadeSteps(a, sources, drawn, file("made_steps.png"));
    result.files.push_back(file("made_steps.png"));
  }

  // index.html
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>ctex report: "
    << Html(fs::path(asset_path).filename().string()) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
       "img{max-width:100%;border:1px solid #ddd}table{border-collapse:collapse}"
       "td,th{padding:3px 10px;border-bottom:1px solid #ddd;text-align:left}"
       ".good{color:#2ea043}.inspect{color:#c88a00}.abrupt{color:#d62728}"
       "figcaption{color:#555;margin:.3em 0 1.5em}</style>\n</head>\n<body>\n";
  h << "<h1>" << Html(asset_path) << "</h1>\n<h2>Summary</h2>\n<table>\n";
  auto row = [&](const std::string& key, const std::string& value) {
    h << "<tr><th>" << Html(key) << "</th><td>" << Html(value) << "</td></tr>\n";
  };
  std::string clips;
  for (const ClipInfo& c : a.clips) {
    clips += (clips.empty() ? "" : ", ") + c.name + " " + std::to_string(c.frame_count);
  }
  row("frames", std::to_string(n) + " in " + std::to_string(a.clips.size()) + " clips: " + clips);
  row("metric", std::string(MetricName(a.metric)) + "; working images " +
                    std::to_string(a.working_width) + "x" + std::to_string(a.working_height));
  row("graph", "k " + std::to_string(a.k_used) + " (asked " + std::to_string(a.graph_options.k) +
                   "), temporal " + std::to_string(a.graph_options.temporal) + ", c " +
                   Fixed(a.graph_options.temporal_factor, -1) + ", " +
                   std::to_string(a.neighbours.size() / 2) + " edges");
  row("dimension", std::to_string(a.dimension) +
                       (a.dims_requested ? " (given)" : " (knee of the residual-variance curve)"));
  std::string rv;
  for (std::size_t i = 0; i < a.residual_variance.size(); ++i) {
    rv += (i ? ", " : "") + Fixed(a.residual_variance[i], 4);
  }
  row("residual variance (ST-Isomap, d = 1..)", rv);
  row("thresholds", "good < " + Cost(a.good_threshold) + ", abrupt > " + Cost(a.abrupt_threshold) +
                        " (" + a.threshold_rule + ")");
  row("longest path", std::to_string(a.max_path_frames) + " frames");
  h << "</table>\n";
  if (!options.skip_heat_map) {
    h << "<h2>Frame distances (Figure 3)</h2>\n<img src=\"figure3_distances.png\" "
         "alt=\"distance matrix heat map\">\n<figcaption>The "
      << n << " x " << n << " matrix, " << Html(provenance)
      << ". Raw, one pixel per entry: <a href=\"distances.png\">distances.png</a>.</figcaption>\n";
  }
  h << "<h2>Embedding (Figure 4)</h2>\n<img src=\"figure4_residual_variance.png\" alt=\"residual "
       "variance against dimension\">\n<figcaption>Residual variance 1 - R<sup>2</sup> of "
       "geodesic against embedded distances; the knee gives the dimension.</figcaption>\n"
       "<img src=\"figure4_embedding.png\" alt=\"2D embedding with its neighbourhood graph\">\n"
       "<figcaption>The first two dimensions, coloured by clip, with the neighbourhood graph"
    << (result.path.empty() ? "" : " and the path") << ".</figcaption>\n";
  if (!result.path.empty()) {
    h << "<h2>Path (Figure 6, Table 1)</h2>\n<img src=\"figure6_filmstrip.png\" alt=\"filmstrip "
         "of the path\">\n<figcaption>Every frame of the shortest path through the keyframes, "
         "without post-processing.</figcaption>\n<table>\n<tr><th>transition</th><th>frames</th>"
         "<th>cost D(a, b)</th><th>continuity error D(next(a), b)</th><th>quality</th></tr>\n";
    for (const PathTransition& t : result.transitions) {
      h << "<tr><td>" << t.from << " &rarr; " << t.to << "</td><td>" << Html(FrameName(a, t.from))
        << " &rarr; " << Html(FrameName(a, t.to)) << "</td><td>" << Cost(t.cost) << "</td><td>"
        << Cost(t.continuity) << "</td><td class=\"" << ctex::TransitionQualityName(t.quality)
        << "\">" << ctex::TransitionQualityName(t.quality) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  if (!made_rows.empty()) {
    h << "<h2>Made inbetweens</h2>\n";
    if (sources.FromAtlas()) {
      h << "<img src=\"made_steps.png\" alt=\"made steps as strips\">\n<figcaption>The "
        << std::min<std::size_t>(kMadeStepRows, made_rows.size()) << " made steps whose cuts cost "
        << "most, of " << made_rows.size() << ": a, p (the frame drawn after a, which the made "
        << "frames start from; not shown), the made frames (green), b. Under each, the cost of "
        << "the step into it (units of the metric).</figcaption>\n";
    }
    h << "<table>\n<tr><th>step</th><th>frames</th><th>made</th><th>cut D(p, b)</th>"
         "<th>worst made step</th></tr>\n";
    for (int i : made_rows) {
      const MadeStepData& step = a.made_steps[std::size_t(i)];
      float worst = step.exit_cost;
      for (const MadeFrameData& m : step.frames) worst = std::max(worst, m.cost);
      h << "<tr><td>" << step.from << " &rarr; " << step.to << "</td><td>"
        << Html(FrameName(a, step.from)) << " &rarr; " << Html(FrameName(a, step.to)) << "</td><td>"
        << step.frames.size() << "</td><td>" << Cost(cut_cost(i)) << "</td><td>" << Cost(worst)
        << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "</body>\n</html>\n";
  WriteFileAtomically(file("index.html"), h.str());
  result.files.push_back(file("index.html"));
  return result;
}

}  // namespace ctex::bake
