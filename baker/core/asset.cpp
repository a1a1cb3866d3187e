// SPDX-License-Identifier: MIT
#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "asset_fields.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/ctex_generated.h"
#include "ctex/version.h"

namespace ctex::bake {

namespace {

void Require(bool condition, const std::string& message) {
  if (!condition) throw Error("asset: " + message);
}

std::string Sizes(std::size_t got, std::size_t expected) {
  return std::to_string(got) + " entries, expected " + std::to_string(expected);
}

// The runtime's bounds check (asset_open.cpp): corners in order, on the w x h canvas.
bool BoxOnCanvas(const PixelBox& b, int width, int height) {
  return b.x0 >= 0 && b.y0 >= 0 && b.x0 <= b.x1 && b.y0 <= b.y1 && b.x1 <= width && b.y1 <= height;
}

}  // namespace

void AssetContents::ValidateExceptPaths() const {
  const std::size_t n = frames.size();
  Require(n >= 3, "frames: " + std::to_string(n) + " frames, at least 3 are needed");
  Require(n <= 65535, "frames: " + std::to_string(n) +
                          " frames; at most 65535 fit the 16-bit first-move tables");
  Require(!clips.empty(), "clips: none");
  std::size_t covered = 0;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    Require(clips[c].first_frame == int(covered) && clips[c].frame_count > 0,
            "clips[" + std::to_string(c) + "]: frames are not contiguous from " +
                std::to_string(covered));
    covered += clips[c].frame_count;
  }
  Require(covered == n,
          "clips: cover " + std::to_string(covered) + " of " + std::to_string(n) + " frames");
  for (std::size_t i = 0; i < n; ++i) {
    Require(frames[i].clip >= 0 && std::size_t(frames[i].clip) < clips.size(),
            "frames[" + std::to_string(i) + "].clip out of range");
  }
  Require(stored_dims >= 1 && dimension >= 1 && dimension <= stored_dims,
          "embedding: dimension " + std::to_string(dimension) + " of " +
              std::to_string(stored_dims) + " stored");
  Require(coordinates.size() == n * std::size_t(stored_dims),
          "embedding.coordinates: " + Sizes(coordinates.size(), n * stored_dims));
  Require(offsets.size() == n + 1, "graph.offsets: " + Sizes(offsets.size(), n + 1));
  Require(offsets[0] == 0, "graph.offsets[0] is not 0");
  for (std::size_t i = 0; i < n; ++i) {
    Require(offsets[i] <= offsets[i + 1],
            "graph.offsets are not ascending at " + std::to_string(i));
  }
  const std::size_t edges = offsets[n];
  Require(neighbours.size() == edges, "graph.neighbours: " + Sizes(neighbours.size(), edges));
  Require(embedding_weight.size() == edges,
          "graph.embedding_weight: " + Sizes(embedding_weight.size(), edges));
  Require(transition_cost.size() == edges,
          "graph.transition_cost: " + Sizes(transition_cost.size(), edges));
  Require(temporal.size() == edges, "graph.temporal: " + Sizes(temporal.size(), edges));
  Require(continuity.size() == edges, "graph.continuity: " + Sizes(continuity.size(), edges));
  Require(path_cost.size() == edges, "graph.path_cost: " + Sizes(path_cost.size(), edges));
  for (std::size_t e = 0; e < edges; ++e) {
    Require(!(continuity[e] < 0.0f) && !std::isinf(continuity[e]),
            "graph.continuity: negative or infinite at edge " + std::to_string(e));
    Require(std::isfinite(path_cost[e]) && path_cost[e] >= 0.0f,
            "graph.path_cost: negative or not finite at edge " + std::to_string(e));
  }
  Require(std::isfinite(continuity_weight) && continuity_weight >= 0.0f,
          "params.continuity_weight: negative or not finite");
  for (std::size_t c = 0; c < clips.size(); ++c) {
    Require(std::isfinite(clips[c].draw_scale) && clips[c].draw_scale > 0.0f,
            "clips[" + std::to_string(c) + "].draw_scale is not positive");
  }
  for (std::size_t i = 0; i < n; ++i) {
    Require(std::isfinite(frames[i].anchor.x) && std::isfinite(frames[i].anchor.y),
            "frames[" + std::to_string(i) + "].anchor is not finite");
    // The runtime refuses larger canvases (its records hold them as int).
    Require(frames[i].source_width >= 0 && frames[i].source_width <= (1 << 20) &&
                frames[i].source_height >= 0 && frames[i].source_height <= (1 << 20),
            "frames[" + std::to_string(i) + "]: source canvas side outside [0, 1048576]");
    Require(BoxOnCanvas(frames[i].bounds, frames[i].source_width, frames[i].source_height),
            "frames[" + std::to_string(i) + "].bounds inverted or outside the source canvas");
  }
  if (atlas) {
    const AtlasContents& at = *atlas;
    Require(!at.pages.empty() && at.pages.size() <= n,
            "atlas.pages: " + std::to_string(at.pages.size()) + " pages, expected 1 to N");
    for (std::size_t p = 0; p < at.pages.size(); ++p) {
      const AtlasPageData& page = at.pages[p];
      Require(!page.name.empty() && page.name != "." && page.name != ".." &&
                  page.name.find_first_of(std::string("/\\\0", 3)) == std::string::npos,
              "atlas.pages[" + std::to_string(p) + "].name '" + page.name +
                  "' is not a plain file name");
      Require(page.width >= 1 && page.height >= 1 && page.width <= 65536 && page.height <= 65536,
              "atlas.pages[" + std::to_string(p) + "]: size outside [1, 65536]");
      Require(!at.embedded || !page.png.empty(),
              "atlas.pages[" + std::to_string(p) + "]: embedded but has no PNG bytes");
    }
    Require(at.padding >= 0 && at.padding <= 1024 && at.extrude >= 0 && at.extrude <= 1024,
            "atlas: padding or extrude outside [0, 1024]");
    const std::size_t shown = n + std::size_t(MadeFrameCount());
    Require(at.sprites.size() == shown,
            "sprites: " + Sizes(at.sprites.size(), shown) + " (drawn and made frames)");
    std::vector<std::pair<int, int>> canvases;
    for (const FrameInfo& f : frames) canvases.emplace_back(f.source_width, f.source_height);
    for (const MadeStepData& step : made_steps) {
      for (const MadeFrameData& m : step.frames) canvases.emplace_back(m.width, m.height);
    }
    for (std::size_t i = 0; i < shown; ++i) {
      const SpriteData& sp = at.sprites[i];
      const std::string where = "sprites[" + std::to_string(i) + "]";
      Require(sp.page >= 0 && std::size_t(sp.page) < at.pages.size(), where + ".page out of range");
      const AtlasPageData& page = at.pages[std::size_t(sp.page)];
      Require(sp.width >= 1 && sp.height >= 1 && sp.x >= 0 && sp.y >= 0 &&
                  sp.x + sp.width <= page.width && sp.y + sp.height <= page.height,
              where + ": rect empty or outside page " + std::to_string(sp.page));
      Require(sp.trim_x >= 0 && sp.trim_y >= 0 && sp.trim_x + sp.width <= canvases[i].first &&
                  sp.trim_y + sp.height <= canvases[i].second,
              where + ": trimmed rect outside the frame's source canvas");
    }
  }
  Require(inbetweens >= 0 && inbetweens <= 64, "inbetweens: outside [0, 64]");
  Require(made_steps.empty() || atlas, "made_steps: made frames need the atlas");
  for (std::size_t i = 0; i < made_steps.size(); ++i) {
    const MadeStepData& step = made_steps[i];
    const std::string where = "made_steps[" + std::to_string(i) + "]";
    Require(step.from >= 0 && std::size_t(step.from) < n && step.to >= 0 &&
                std::size_t(step.to) < n && step.from != step.to,
            where + ": from or to out of range, or equal");
    Require(i == 0 || std::make_pair(made_steps[i - 1].from, made_steps[i - 1].to) <
                          std::make_pair(step.from, step.to),
            where + ": not sorted by (from, to), or given twice");
    Require(FindEdge(*this, step.from, step.to) >= 0, where + ": not an edge of the graph");
    Require(!step.frames.empty() && step.frames.size() <= 64, where + ": frames outside [1, 64]");
    Require(std::isfinite(step.exit_cost) && step.exit_cost >= 0.0f,
            where + ".exit_cost negative or not finite");
    for (const MadeFrameData& m : step.frames) {
      const MadeFrameData& first = step.frames.front();
      Require(m.width >= 1 && m.height >= 1 && m.width <= (1 << 20) && m.height <= (1 << 20),
              where + ": a frame's canvas side outside [1, 1048576]");
      Require(m.width == first.width && m.height == first.height && m.anchor == first.anchor,
              where + ": its frames differ in canvas or anchor");
      Require(BoxOnCanvas(m.bounds, m.width, m.height),
              where + ": a frame's bounds inverted or outside its canvas");
      Require(std::isfinite(m.anchor.x) && std::isfinite(m.anchor.y) &&
                  std::isfinite(m.centroid.x) && std::isfinite(m.centroid.y) &&
                  std::isfinite(m.pixel_volume) && m.pixel_volume >= 0.0f &&
                  std::isfinite(m.cost) && m.cost >= 0.0f,
              where + ": a frame's anchor, centroid, volume or cost is not finite or negative");
    }
  }
  for (std::size_t i = 0; i < event_names.size(); ++i) {
    Require(!event_names[i].empty(), "event_names[" + std::to_string(i) + "] is empty");
    for (std::size_t j = 0; j < i; ++j) {
      Require(event_names[j] != event_names[i], "event_names: '" + event_names[i] + "' twice");
    }
  }
  for (std::size_t i = 0; i < frame_events.size(); ++i) {
    const FrameEventData& e = frame_events[i];
    Require(e.frame >= 0 && std::size_t(e.frame) < n && e.name >= 0 &&
                std::size_t(e.name) < event_names.size(),
            "frame_events[" + std::to_string(i) + "]: frame or name out of range");
    Require(i == 0 || frame_events[i - 1].frame < e.frame ||
                (frame_events[i - 1].frame == e.frame && frame_events[i - 1].name < e.name),
            "frame_events: not sorted by frame then name, or an event twice");
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      Require(neighbours[e] < n, "graph.neighbours: index out of range");
      Require(e == offsets[i] || neighbours[e - 1] < neighbours[e],
              "graph.neighbours of frame " + std::to_string(i) + " are not strictly ascending");
    }
  }
}

void AssetContents::Validate() const {
  ValidateExceptPaths();
  const std::size_t n = frames.size();
  try {
    first_moves.Validate(offsets);
  } catch (const Error& error) {
    throw Error(std::string("asset: ") + error.what());
  }
  Require(max_path_frames >= 1 && max_path_frames <= n,
          "paths.max_path_frames " + std::to_string(max_path_frames) + " outside [1, N]");
  Require(std::isfinite(good_threshold) && std::isfinite(abrupt_threshold) &&
              good_threshold <= abrupt_threshold,
          "thresholds: good " + std::to_string(good_threshold) + " must not exceed abrupt " +
              std::to_string(abrupt_threshold));
}

int AssetContents::MadeFrameCount() const {
  std::size_t count = 0;
  for (const MadeStepData& step : made_steps) count += step.frames.size();
  return int(count);
}

FrameInfo AssetContents::ShownFrame(int frame) const {
  if (frame >= 0 && std::size_t(frame) < frames.size()) return frames[std::size_t(frame)];
  int index = frame - int(frames.size());
  for (const MadeStepData& step : made_steps) {
    if (index >= 0 && std::size_t(index) < step.frames.size()) {
      const MadeFrameData& m = step.frames[std::size_t(index)];
      FrameInfo f;
      f.clip = frames[std::size_t(step.from)].clip;
      f.index_in_clip = -1;
      f.source_width = m.width;
      f.source_height = m.height;
      f.centroid = m.centroid;
      f.pixel_volume = m.pixel_volume;
      f.bounds = m.bounds;
      f.anchor = m.anchor;
      return f;
    }
    index -= int(step.frames.size());
  }
  throw Error("frame " + std::to_string(frame) + " out of range (" + std::to_string(frames.size()) +
              " drawn and " + std::to_string(MadeFrameCount()) + " made frames)");
}

std::vector<glm::vec2> AssetContents::ClipShifts() const {
  std::vector<glm::vec2> shifts(clips.size(), glm::vec2(0.0f));
  if (clips.size() <= 1) return shifts;
  double sx = 0, sy = 0;
  for (const FrameInfo& f : frames) sx += f.anchor.x, sy += f.anchor.y;
  const double rx = sx / double(frames.size()), ry = sy / double(frames.size());
  for (std::size_t c = 0; c < clips.size(); ++c) {
    double cx = 0, cy = 0;
    const ClipInfo& clip = clips[c];
    for (int i = clip.first_frame; i < clip.first_frame + clip.frame_count; ++i) {
      cx += frames[std::size_t(i)].anchor.x, cy += frames[std::size_t(i)].anchor.y;
    }
    shifts[c] = {float(rx - cx / clip.frame_count), float(ry - cy / clip.frame_count)};
  }
  return shifts;
}

std::string BuildAssetBytes(const AssetContents& a) {
  a.Validate();
  namespace s = ctex::schema;
  flatbuffers::FlatBufferBuilder b(1 << 16);
  // Defaults are written too, so every field is present whatever its value.
  b.ForceDefaults(true);

  std::vector<flatbuffers::Offset<s::Clip>> clips;
  for (const ClipInfo& clip : a.clips) {
    clips.push_back(s::CreateClip(b, b.CreateString(clip.name), std::uint32_t(clip.first_frame),
                                  std::uint32_t(clip.frame_count), clip.fps,
                                  b.CreateString(clip.origin), clip.loops, clip.draw_scale));
  }
  // Source files, each named once, in first-use order.
  std::vector<std::string> files;
  std::vector<s::FrameRecord> records;
  std::vector<s::Vec2> anchors;
  for (const FrameInfo& f : a.frames) {
    anchors.emplace_back(f.anchor.x, f.anchor.y);
    std::uint32_t file = 0;
    while (file < files.size() && files[file] != f.source_file) ++file;
    if (file == files.size()) files.push_back(f.source_file);
    records.emplace_back(std::uint32_t(f.clip), std::uint32_t(f.index_in_clip), file,
                         std::uint32_t(f.subimage), std::uint32_t(f.source_width),
                         std::uint32_t(f.source_height), s::Vec2(f.centroid.x, f.centroid.y),
                         s::Vec2(f.velocity.x, f.velocity.y), f.pixel_volume,
                         s::Box(f.bounds.x0, f.bounds.y0, f.bounds.x1, f.bounds.y1));
  }
  std::vector<flatbuffers::Offset<flatbuffers::String>> file_names;
  for (const auto& file : files) file_names.push_back(b.CreateString(file));

  const s::Vec2 pivot(a.pivot.x, a.pivot.y);
  const auto params = s::CreateBakeParams(
      b, static_cast<s::Metric>(a.metric), std::uint32_t(a.graph_options.k),
      std::uint32_t(a.k_used), std::uint32_t(a.graph_options.temporal),
      a.graph_options.temporal_factor,
      a.graph_options.connect == ConnectMode::kGrow     ? s::ConnectMode::Grow
      : a.graph_options.connect == ConnectMode::kBridge ? s::ConnectMode::Bridge
                                                        : s::ConnectMode::Auto,
      std::uint32_t(a.components_before), std::uint32_t(a.bridges_added),
      std::uint32_t(a.dims_requested), std::uint32_t(a.load_options.working_size),
      std::uint32_t(a.working_width), std::uint32_t(a.working_height), a.working_scale,
      a.load_options.key_tolerance, a.canny_sigma, a.path_slack,
      std::uint8_t(a.silhouette_edges ? (*a.silhouette_edges ? 1 : 2) : 0),
      static_cast<s::Anchor>(a.anchor), &pivot, a.continuity_weight, a.clip_scale_auto,
      std::uint32_t(a.inbetweens));
  const auto embedding =
      s::CreateEmbedding(b, std::uint32_t(a.dimension), std::uint32_t(a.stored_dims),
                         b.CreateVector(a.coordinates), b.CreateVector(a.residual_variance),
                         b.CreateVector(a.residual_variance_isomap), b.CreateVector(a.eigenvalues));
  const auto graph = s::CreateGraph(b, b.CreateVector(a.offsets), b.CreateVector(a.neighbours),
                                    b.CreateVector(a.embedding_weight),
                                    b.CreateVector(a.transition_cost), b.CreateVector(a.temporal),
                                    b.CreateVector(a.continuity), b.CreateVector(a.path_cost));
  const PackedRows rows = PackRows(a.first_moves);
  const auto paths =
      s::CreatePathTables(b, 0, a.max_path_frames, b.CreateVector(a.first_moves.target_rank), 0, 0,
                          0, std::uint8_t(a.first_moves.edge_bits), a.first_moves.step_slack,
                          b.CreateVector(rows.starts), b.CreateVector(rows.bytes));
  const auto thresholds = s::CreateThresholds(b, a.good_threshold, a.abrupt_threshold,
                                              b.CreateString(a.threshold_rule));
  flatbuffers::Offset<s::Atlas> atlas = 0;
  flatbuffers::Offset<flatbuffers::Vector<const s::Sprite*>> sprites = 0;
  if (a.atlas) {
    std::vector<flatbuffers::Offset<s::AtlasPage>> pages;
    for (const AtlasPageData& page : a.atlas->pages) {
      const auto png = a.atlas->embedded
                           ? b.CreateVector(reinterpret_cast<const std::uint8_t*>(page.png.data()),
                                            page.png.size())
                           : b.CreateVector(static_cast<const std::uint8_t*>(nullptr), 0);
      pages.push_back(s::CreateAtlasPage(b, b.CreateString(page.name), std::uint32_t(page.width),
                                         std::uint32_t(page.height), png));
    }
    atlas = s::CreateAtlas(b, b.CreateVector(pages), std::uint32_t(a.atlas->padding),
                           std::uint32_t(a.atlas->extrude), a.atlas->premultiplied,
                           a.atlas->power_of_two, std::uint32_t(a.atlas->max_page_size));
    std::vector<s::Sprite> rects;
    for (const SpriteData& sp : a.atlas->sprites) {
      rects.emplace_back(std::uint32_t(sp.page), std::uint32_t(sp.x), std::uint32_t(sp.y),
                         std::uint32_t(sp.width), std::uint32_t(sp.height), sp.trim_x, sp.trim_y);
    }
    sprites = b.CreateVectorOfStructs(rects);
  }
  std::vector<flatbuffers::Offset<flatbuffers::String>> event_names;
  for (const std::string& name : a.event_names) event_names.push_back(b.CreateString(name));
  std::vector<s::FrameEvent> frame_events;
  for (const FrameEventData& e : a.frame_events) {
    frame_events.emplace_back(std::uint32_t(e.frame), std::uint32_t(e.name));
  }
  std::vector<s::MadeStep> made_steps;
  std::vector<s::MadeFrame> made_frames;
  for (const MadeStepData& step : a.made_steps) {
    made_steps.emplace_back(std::uint32_t(step.from), std::uint32_t(step.to),
                            std::uint32_t(made_frames.size()), std::uint32_t(step.frames.size()),
                            step.exit_cost);
    for (const MadeFrameData& m : step.frames) {
      made_frames.emplace_back(std::uint32_t(made_steps.size() - 1), std::uint32_t(m.width),
                               std::uint32_t(m.height), s::Vec2(m.anchor.x, m.anchor.y),
                               s::Vec2(m.centroid.x, m.centroid.y), m.pixel_volume,
                               s::Box(m.bounds.x0, m.bounds.y0, m.bounds.x1, m.bounds.y1), m.cost);
    }
  }
  const auto asset = s::CreateAsset(
      b, kFormatVersion, b.CreateString(std::string("ctex-bake ") + VersionString()), params,
      b.CreateVector(clips), b.CreateVectorOfStructs(records), b.CreateVector(file_names),
      embedding, graph, paths, thresholds, b.CreateVectorOfStructs(anchors), atlas, sprites,
      b.CreateVector(event_names), b.CreateVectorOfStructs(frame_events),
      b.CreateVectorOfStructs(made_steps), b.CreateVectorOfStructs(made_frames));
  s::FinishAssetBuffer(b, asset);
  return std::string(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize());
}

void WriteAsset(const std::string& path, const AssetContents& contents) {
  WriteFileAtomically(path, BuildAssetBytes(contents));
}

}  // namespace ctex::bake

namespace ctex::bake {

using internal::ToVector;

namespace internal {

AssetContents ContentsOf(const ctex::Asset& asset) {
  namespace s = ctex::schema;
  const s::Asset* root = s::GetAsset(asset.Bytes().data());
  AssetContents a;
  a.format_version = asset.FormatVersion();
  internal::ReadFieldsTheRuntimeDoesNotExpose(*root, &a);
  for (int c = 0; c < asset.ClipCount(); ++c) {
    const ctex::ClipRecord clip = asset.Clip(c);
    a.clips.push_back({std::string(clip.name), std::string(clip.origin), clip.first_frame,
                       clip.frame_count, clip.fps, clip.loops, clip.draw_scale});
  }
  const int n = asset.FrameCount();
  a.frames.reserve(std::size_t(n));
  a.offsets.assign(1, 0);
  for (int i = 0; i < n; ++i) {
    const ctex::FrameRecord r = asset.Frame(i);
    FrameInfo f;
    f.clip = r.clip;
    f.index_in_clip = r.index_in_clip;
    f.source_file = std::string(asset.SourceFile(r.source_file));
    f.subimage = r.subimage;
    f.source_width = r.source_width;
    f.source_height = r.source_height;
    f.centroid.x = r.centroid.x, f.centroid.y = r.centroid.y;
    f.velocity.x = r.velocity.x, f.velocity.y = r.velocity.y;
    f.pixel_volume = r.pixel_volume;
    f.bounds.x0 = r.bounds.x0, f.bounds.y0 = r.bounds.y0;
    f.bounds.x1 = r.bounds.x1, f.bounds.y1 = r.bounds.y1;
    f.anchor = r.anchor;
    a.frames.push_back(std::move(f));
    const auto neighbours = asset.Neighbours(i);
    const auto costs = asset.NeighbourCosts(i);
    const auto continuity = asset.NeighbourContinuity(i);
    const auto path_costs = asset.NeighbourPathCosts(i);
    a.neighbours.insert(a.neighbours.end(), neighbours.begin(), neighbours.end());
    a.transition_cost.insert(a.transition_cost.end(), costs.begin(), costs.end());
    a.continuity.insert(a.continuity.end(), continuity.begin(), continuity.end());
    a.path_cost.insert(a.path_cost.end(), path_costs.begin(), path_costs.end());
    a.offsets.push_back(std::uint32_t(a.neighbours.size()));
  }
  a.dimension = asset.EmbeddingDimension();
  a.stored_dims = asset.StoredDimensions();
  const auto coordinates = asset.EmbeddingCoordinates();
  a.coordinates.assign(coordinates.begin(), coordinates.end());
  const s::PathTables* paths = root->paths();
  a.first_moves.target_rank = ToVector(paths->target_rank());
  a.first_moves.edge_bits = paths->edge_bits();
  a.first_moves.step_slack = asset.StepSlack();
  // Open decoded every row already, so this cannot throw.
  UnpackRows(ToVector(paths->row_starts()), paths->rows()->data(), paths->rows()->size(),
             &a.first_moves);
  a.max_path_frames = std::uint32_t(asset.MaxPathFrames());
  a.good_threshold = asset.DefaultThresholds().good;
  a.abrupt_threshold = asset.DefaultThresholds().abrupt;
  a.threshold_rule = std::string(asset.ThresholdRule());
  a.continuity_weight = asset.ContinuityWeight();
  a.anchor = asset.Anchor();
  const ctex::AtlasInfo atlas = asset.Atlas();
  if (atlas.page_count > 0) {
    AtlasContents& at = a.atlas.emplace();
    at.padding = atlas.padding;
    at.extrude = atlas.extrude;
    at.premultiplied = atlas.premultiplied;
    at.power_of_two = atlas.power_of_two;
    at.max_page_size = atlas.max_page_size;
    for (int p = 0; p < atlas.page_count; ++p) {
      const ctex::AtlasPageRecord page = asset.AtlasPage(p);
      at.embedded = at.embedded || !page.png.empty();
      at.pages.push_back(
          {std::string(page.name), page.width, page.height,
           std::string(reinterpret_cast<const char*>(page.png.data()), page.png.size())});
    }
    for (int i = 0; i < asset.ShownFrameCount(); ++i) {
      const ctex::SpriteRect r = asset.Sprite(i);
      at.sprites.push_back({r.page, r.x, r.y, r.width, r.height, r.trim_x, r.trim_y});
    }
  }
  for (int i = 0; i < asset.EventNameCount(); ++i) {
    a.event_names.emplace_back(asset.EventName(i));
  }
  for (const ctex::FrameEventRecord& e : asset.AllFrameEvents()) {
    a.frame_events.push_back({int(e.frame), int(e.name)});
  }
  for (int i = 0; i < asset.MadeStepCount(); ++i) {
    const ctex::MadeStepRecord step = asset.MadeStep(i);
    MadeStepData& out = a.made_steps.emplace_back();
    out.from = step.from;
    out.to = step.to;
    out.exit_cost = step.exit_cost;
    for (int k = 0; k < step.frame_count; ++k) {
      const int frame = step.first_frame + k;
      const ctex::FrameRecord r = asset.Frame(frame);
      out.frames.push_back({r.source_width,
                            r.source_height,
                            r.anchor,
                            r.centroid,
                            r.pixel_volume,
                            {r.bounds.x0, r.bounds.y0, r.bounds.x1, r.bounds.y1},
                            asset.TransitionCost(k == 0 ? step.from : frame - 1, frame)});
    }
  }
  return a;
}

void ReadFieldsTheRuntimeDoesNotExpose(const schema::Asset& root, AssetContents* a) {
  namespace s = ctex::schema;
  const s::BakeParams* p = root.params();
  a->metric = static_cast<Metric>(p->metric());
  a->graph_options.k = int(p->k());
  a->graph_options.temporal = int(p->temporal());
  a->graph_options.temporal_factor = p->temporal_factor();
  a->graph_options.connect = p->connect() == s::ConnectMode::Grow     ? ConnectMode::kGrow
                             : p->connect() == s::ConnectMode::Bridge ? ConnectMode::kBridge
                                                                      : ConnectMode::kAuto;
  a->k_used = int(p->k_used());
  a->components_before = int(p->components_before());
  a->bridges_added = int(p->bridges_added());
  a->dims_requested = int(p->dims_requested());
  a->load_options.working_size = int(p->working_size());
  a->load_options.key_tolerance = p->key_tolerance();
  a->canny_sigma = p->canny_sigma();
  a->path_slack = p->path_slack();
  if (p->silhouette_edges() == 1 || p->silhouette_edges() == 2) {
    a->silhouette_edges = p->silhouette_edges() == 1;
  }
  a->working_width = int(p->working_width());
  a->working_height = int(p->working_height());
  a->working_scale = p->working_scale();
  if (p->pivot()) a->pivot = {p->pivot()->x(), p->pivot()->y()};
  a->clip_scale_auto = p->clip_scale_auto();
  a->inbetweens = int(p->inbetweens());
  const s::Embedding* e = root.embedding();
  a->residual_variance = ToVector(e->residual_variance());
  a->residual_variance_isomap = ToVector(e->residual_variance_isomap());
  a->eigenvalues = ToVector(e->eigenvalues());
  const s::Graph* g = root.graph();
  a->embedding_weight = ToVector(g->embedding_weight());
  a->temporal = ToVector(g->temporal());
}

std::string ReadAssetFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace internal

AssetContents ParseAssetBytes(const std::string& bytes, const std::string& name) {
  // The runtime reads the FlatBuffer in place and needs 4-byte alignment; a string's heap buffer
  // has it, a short (in-object) or offset one may not.
  std::vector<std::uint32_t> aligned;
  const void* data = bytes.data();
  if (reinterpret_cast<std::uintptr_t>(data) % alignof(std::uint32_t) != 0) {
    aligned.resize((bytes.size() + 3) / 4);
    std::memcpy(aligned.data(), bytes.data(), bytes.size());
    data = aligned.data();
  }
  ctex::Asset asset;
  if (const ctex::Status status = asset.Open(data, bytes.size()); !status.IsOk()) {
    throw Error(name + ": " + status.Message());
  }
  AssetContents contents = internal::ContentsOf(asset);
  // What the tools draw (embeddings, graphs, curves) needs every table the baker writes; an asset
  // that plays but lacks one is refused here, with the field named, rather than read past.
  try {
    contents.Validate();
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
  return contents;
}

AssetContents ReadAsset(const std::string& path) {
  return ParseAssetBytes(internal::ReadAssetFile(path), path);
}

int AssetContents::FirstMove(int from, int to) const {
  return first_moves.Next(offsets, neighbours, from, to);
}

std::size_t AssetContents::StoredFirstMoveBytes() const {
  if (format_version == 1) return frames.size() * frames.size() * sizeof(std::uint16_t);
  return format_version == 2 ? first_moves.FormatTwoBytes() : first_moves.Bytes();
}

long FindEdge(const AssetContents& contents, int u, int v) {
  if (u < 0 || std::size_t(u) + 1 >= contents.offsets.size()) return -1;
  const auto begin = contents.neighbours.begin() + contents.offsets[u];
  const auto end = contents.neighbours.begin() + contents.offsets[u + 1];
  const auto it = std::lower_bound(begin, end, std::uint32_t(v));
  return it != end && *it == std::uint32_t(v) ? long(it - contents.neighbours.begin()) : -1;
}

}  // namespace ctex::bake
