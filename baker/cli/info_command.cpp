// SPDX-License-Identifier: MIT
// `ctex-bake info`: what an asset holds, for a person or (--json) a script.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/atlas.h"
#include "text_format.h"

namespace ctex::bake::cli {
namespace {

int RunInfo(Args& args) {
  const bool json = args.Flag("--json");
  const std::vector<std::string> positional = args.Finish(1, 1, "info sprite.ctex [--json]");
  const std::string& path = positional[0];
  const AssetContents a = ReadAsset(path);
  const std::size_t n = a.frames.size();
  const std::size_t edges = a.neighbours.size();
  const std::size_t file_bytes = std::filesystem::file_size(path);
  struct Table {
    const char* name;
    std::size_t bytes;
  };
  // What the file stores, against the raw N x N uint16 table.
  const std::size_t raw_first_move_bytes = n * n * sizeof(std::uint16_t);
  const std::size_t first_move_bytes = a.StoredFirstMoveBytes();
  const std::vector<Table> tables = {
      {"first_move", first_move_bytes},
      {"graph", (a.offsets.size() + a.neighbours.size()) * 4 + edges * (4 + 4 + 1)},
      {"embedding", a.coordinates.size() * 4},
      {"frames", n * 56},
  };
  std::size_t max_degree = 0;
  for (std::size_t i = 0; i < n; ++i) {
    max_degree = std::max<std::size_t>(max_degree, a.offsets[i + 1] - a.offsets[i]);
  }
  const double mean_degree = double(edges) / double(n);
  // Made inbetweens: their frames and the atlas area their rects take beside the drawn ones'.
  const int made_frames = a.MadeFrameCount();
  double drawn_area = 0, made_area = 0;
  if (a.atlas) {
    for (std::size_t i = 0; i < a.atlas->sprites.size(); ++i) {
      const SpriteData& sp = a.atlas->sprites[i];
      (i < n ? drawn_area : made_area) += double(sp.width) * sp.height;
    }
  }
  if (json) {
    std::printf("{\n  \"file\": %s,\n  \"file_bytes\": %zu,\n  \"format_version\": %u,\n",
                JsonString(path).c_str(), file_bytes, a.format_version);
    std::printf("  \"frames\": %zu,\n  \"clips\": [", n);
    for (std::size_t c = 0; c < a.clips.size(); ++c) {
      std::printf("%s{\"name\": %s, \"first_frame\": %d, \"frame_count\": %d, \"fps\": %s",
                  c ? ", " : "", JsonString(a.clips[c].name).c_str(), a.clips[c].first_frame,
                  a.clips[c].frame_count, JsonNumber(a.clips[c].fps).c_str());
      std::printf(", \"draw_scale\": %s}", JsonNumber(a.clips[c].draw_scale).c_str());
    }
    std::printf("],\n  \"anchor\": %s,\n  \"pivot\": [%s, %s],\n  \"clip_scale_auto\": %s",
                JsonString(AnchorModeName(a.anchor)).c_str(), JsonNumber(a.pivot.x).c_str(),
                JsonNumber(a.pivot.y).c_str(), a.clip_scale_auto ? "true" : "false");
    std::printf(",\n  \"metric\": %s,\n  \"k\": %d,\n  \"k_used\": %d,\n  \"temporal\": %d,\n",
                JsonString(MetricName(a.metric)).c_str(), a.graph_options.k, a.k_used,
                a.graph_options.temporal);
    std::printf("  \"temporal_factor\": %s,\n  \"connect\": %s,\n  \"components_before\": %d,\n",
                JsonNumber(a.graph_options.temporal_factor).c_str(),
                JsonString(ConnectModeName(a.graph_options.connect)).c_str(), a.components_before);
    std::printf("  \"bridges_added\": %d,\n  \"dimension\": %d,\n  \"dims_requested\": %s,\n",
                a.bridges_added, a.dimension,
                a.dims_requested ? std::to_string(a.dims_requested).c_str() : "\"auto\"");
    std::printf("  \"residual_variance\": %s,\n  \"residual_variance_isomap\": %s,\n",
                JsonArray(a.residual_variance).c_str(),
                JsonArray(a.residual_variance_isomap).c_str());
    std::printf("  \"edges\": %zu,\n  \"mean_degree\": %s,\n  \"max_degree\": %zu,\n", edges / 2,
                JsonNumber(mean_degree).c_str(), max_degree);
    std::printf("  \"good\": %s,\n  \"abrupt\": %s,\n  \"threshold_rule\": %s,\n",
                JsonNumber(a.good_threshold).c_str(), JsonNumber(a.abrupt_threshold).c_str(),
                JsonString(a.threshold_rule).c_str());
    std::printf("  \"max_path_frames\": %u,\n  \"working_size\": [%d, %d],\n", a.max_path_frames,
                a.working_width, a.working_height);
    std::printf("  \"first_move_bytes\": %zu,\n  \"first_move_raw_bytes\": %zu,\n",
                first_move_bytes, raw_first_move_bytes);
    std::printf("  \"silhouette_edges\": %s,\n", !a.silhouette_edges   ? "null"
                                                 : *a.silhouette_edges ? "true"
                                                                       : "false");
    std::printf("  \"first_move_runs\": %zu,\n  \"path_slack\": %s,\n  \"step_slack\": %s,\n",
                a.first_moves.runs.size(), JsonNumber(a.path_slack).c_str(),
                JsonNumber(a.first_moves.step_slack).c_str());
    if (a.atlas) {
      const AtlasContents& at = *a.atlas;
      std::printf("  \"atlas\": {\"pages\": [");
      for (std::size_t p = 0; p < at.pages.size(); ++p) {
        std::printf("%s{\"name\": %s, \"width\": %d, \"height\": %d, \"embedded_bytes\": %zu}",
                    p ? ", " : "", JsonString(at.pages[p].name).c_str(), at.pages[p].width,
                    at.pages[p].height, at.pages[p].png.size());
      }
      std::printf("], \"embedded\": %s, \"padding\": %d, \"extrude\": %d, ",
                  at.embedded ? "true" : "false", at.padding, at.extrude);
      std::printf("\"premultiplied\": %s, \"power_of_two\": %s, \"max_page_size\": %d, ",
                  at.premultiplied ? "true" : "false", at.power_of_two ? "true" : "false",
                  at.max_page_size);
      std::printf("\"fill\": %s, \"shared_frames\": %d},\n", JsonNumber(AtlasFill(at)).c_str(),
                  AtlasSharedFrames(at));
    } else {
      std::printf("  \"atlas\": null,\n");
    }
    std::printf("  \"event_names\": [");
    for (std::size_t e = 0; e < a.event_names.size(); ++e) {
      std::printf("%s%s", e ? ", " : "", JsonString(a.event_names[e]).c_str());
    }
    std::printf("],\n  \"frame_events\": %zu,\n", a.frame_events.size());
    std::printf(
        "  \"inbetweens\": {\"most_per_step\": %d, \"steps\": %zu, \"frames\": %d, "
        "\"drawn_area\": %.0f, \"made_area\": %.0f},\n",
        a.inbetweens, a.made_steps.size(), made_frames, drawn_area, made_area);
    std::printf("  \"table_bytes\": {");
    for (std::size_t t = 0; t < tables.size(); ++t) {
      std::printf("%s\"%s\": %zu", t ? ", " : "", tables[t].name, tables[t].bytes);
    }
    std::printf("}\n}\n");
    return 0;
  }
  std::printf("%s: .ctex format %u, %s\n", path.c_str(), a.format_version,
              FormatBytes(file_bytes).c_str());
  std::printf("frames      %zu in %zu clips:", n, a.clips.size());
  for (const ClipInfo& clip : a.clips) std::printf(" %s %d,", clip.name.c_str(), clip.frame_count);
  std::printf("\b \n");
  std::string scaled;
  for (const ClipInfo& clip : a.clips) {
    if (clip.draw_scale == 1.0f) continue;
    char factor[32];
    std::snprintf(factor, sizeof factor, " x%.3g", clip.draw_scale);
    scaled += (scaled.empty() ? "" : ", ") + clip.name + factor;
  }
  std::printf("draw scale  %s (%s)\n", scaled.empty() ? "1 for every clip" : scaled.c_str(),
              a.clip_scale_auto ? "detected" : "given or off");
  if (a.anchor == AnchorMode::kPivot) {
    std::printf("anchor      pivot %g,%g (source pixels at draw scale 1)\n", a.pivot.x, a.pivot.y);
  } else {
    std::printf("anchor      %s\n", a.anchor == AnchorMode::kGround
                                        ? "ground (bottom centre of the coverage)"
                                        : "centroid (the paper)");
  }
  const char* silhouette = !a.silhouette_edges   ? ""
                           : *a.silhouette_edges ? " (silhouette edges on)"
                                                 : " (silhouette edges off)";
  std::printf("metric      %s%s; working images %dx%d\n", MetricName(a.metric),
              a.metric == Metric::kHausdorff ? silhouette : "", a.working_width, a.working_height);
  std::printf(
      "graph       k %d (asked %d), temporal %d, c %g, %s; %zu edges, degree mean %.1f max %zu\n",
      a.k_used, a.graph_options.k, a.graph_options.temporal, a.graph_options.temporal_factor,
      ConnectModeName(a.graph_options.connect), edges / 2, mean_degree, max_degree);
  if (a.components_before > 1) {
    std::printf("            %d components before connecting; %d bridges added\n",
                a.components_before, a.bridges_added);
  }
  std::printf("dimension   %d (%s)\n", a.dimension,
              a.dims_requested ? "given" : "knee of the residual-variance curve");
  std::printf("residual variance by dimension (ST-Isomap%s):\n",
              a.residual_variance_isomap.empty() ? "" : " | plain Isomap");
  for (std::size_t d = 0; d < a.residual_variance.size(); ++d) {
    const int bar = int(std::lround(40 * std::clamp(a.residual_variance[d], 0.0f, 1.0f)));
    std::printf("  %2zu  %.4f", d + 1, a.residual_variance[d]);
    if (d < a.residual_variance_isomap.size())
      std::printf(" | %.4f", a.residual_variance_isomap[d]);
    std::printf("  %s%s\n", std::string(bar, '#').c_str(),
                int(d + 1) == a.dimension ? "  <- chosen" : "");
  }
  std::printf("thresholds  good < %.4g, abrupt > %.4g (%s)\n", a.good_threshold, a.abrupt_threshold,
              a.threshold_rule.c_str());
  std::printf("paths       longest %u frames; %s\n", a.max_path_frames,
              a.first_moves.step_slack > 0.0f
                  ? ("within " + std::to_string(a.first_moves.step_slack) + " per step of the " +
                     "shortest (slack " + std::to_string(a.path_slack) + " of the median edge)")
                        .c_str()
                  : "shortest");
  std::printf("first moves %s stored, %s raw (%.1fx smaller); %zu runs, %.1f per frame\n",
              FormatBytes(first_move_bytes).c_str(), FormatBytes(raw_first_move_bytes).c_str(),
              double(raw_first_move_bytes) / double(first_move_bytes), a.first_moves.runs.size(),
              double(a.first_moves.runs.size()) / double(n));
  if (a.atlas) {
    // DescribeAtlas without its "atlas: " label, then each page.
    std::printf("atlas       %s\n", DescribeAtlas(*a.atlas).substr(7).c_str());
    for (const AtlasPageData& page : a.atlas->pages) {
      std::printf(
          "  %-22s %dx%d%s\n", page.name.c_str(), page.width, page.height,
          a.atlas->embedded ? (", " + FormatBytes(page.png.size()) + " embedded").c_str() : "");
    }
  } else {
    std::printf(
        "atlas       none (baked with --no-atlas, or upgraded without its source images)\n");
  }
  std::printf("events      %zu authored on frames, %zu names\n", a.frame_events.size(),
              a.event_names.size());
  if (a.inbetweens == 0) {
    std::printf("inbetweens  none (baked without --inbetweens)\n");
  } else {
    std::printf(
        "inbetweens  %d frames made for %zu path steps (at most %d a step); their rects "
        "add %.0f%% to the drawn frames' atlas area\n",
        made_frames, a.made_steps.size(), a.inbetweens,
        drawn_area > 0 ? 100.0 * made_area / drawn_area : 0.0);
  }
  std::printf("tables:\n");
  for (const Table& t : tables) std::printf("  %-12s %s\n", t.name, FormatBytes(t.bytes).c_str());
  return 0;
}

}  // namespace

const Command kInfoCommand = {"info",
                              "  info sprite.ctex [--json]\n"
                              "      what an asset holds: clips, graph, embedding, table sizes\n",
                              RunInfo};

}  // namespace ctex::bake::cli
