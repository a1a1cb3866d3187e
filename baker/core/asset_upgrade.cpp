// SPDX-License-Identifier: MIT
// ReadAssetForUpgrade: the one reader of formats 1 to 5, which the runtime no longer opens, so
// that `ctex-bake upgrade` can rewrite them in the current format.
#include <flatbuffers/flatbuffers.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "asset_fields.h"
#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/asset_upgrade.h"
#include "ctex/bake/error.h"
#include "ctex/bake/first_moves.h"
#include "ctex/ctex_generated.h"

namespace ctex::bake {

namespace {

namespace s = ctex::schema;
using internal::ToVector;

// Everything of a format 1 to 4 asset but its path tables. `root` passed the FlatBuffers
// verifier, which proves offsets and sizes but no index: the indices read here are checked.
void ReadLegacyFields(const s::Asset& root, const std::string& name, AssetContents* a) {
  internal::ReadFieldsTheRuntimeDoesNotExpose(root, a);
  const bool format4 = a->format_version == 4;
  for (const s::Clip* clip : *root.clips()) {
    // Loop flags and draw scales are format 4's: an older clip neither loops nor is rescaled.
    a->clips.push_back({clip->name()->str(), clip->origin() ? clip->origin()->str() : "",
                        int(clip->first_frame()), int(clip->frame_count()), clip->fps(),
                        format4 && clip->loops(), format4 ? clip->draw_scale() : 1.0f});
  }
  const auto* anchors = root.anchors();
  if (format4 && (!anchors || anchors->size() != root.frames()->size())) {
    throw Error(name + ": corrupt .ctex asset (anchors: missing or not one per frame)");
  }
  const auto* files = root.source_files();
  for (const s::FrameRecord* r : *root.frames()) {
    FrameInfo f;
    f.clip = int(r->clip());
    f.index_in_clip = int(r->index_in_clip());
    if (r->source_file() >= files->size()) {
      throw Error(name + ": corrupt .ctex asset (a frame names source file " +
                  std::to_string(r->source_file()) + " of " + std::to_string(files->size()) + ")");
    }
    f.source_file = files->Get(r->source_file())->str();
    f.subimage = int(r->subimage());
    f.source_width = int(r->source_width());
    f.source_height = int(r->source_height());
    f.centroid.x = r->centroid().x(), f.centroid.y = r->centroid().y();
    f.velocity.x = r->velocity().x(), f.velocity.y = r->velocity().y();
    f.pixel_volume = r->pixel_volume();
    f.bounds.x0 = r->bounds().x0(), f.bounds.y0 = r->bounds().y0();
    f.bounds.x1 = r->bounds().x1(), f.bounds.y1 = r->bounds().y1();
    // Formats 1 to 3 held the centroid in place (the paper).
    f.anchor = f.centroid;
    if (format4) {
      const s::Vec2* anchor = anchors->Get(flatbuffers::uoffset_t(a->frames.size()));
      f.anchor = {anchor->x(), anchor->y()};
    }
    a->frames.push_back(std::move(f));
  }
  const s::Embedding* e = root.embedding();
  a->dimension = int(e->dimension());
  a->stored_dims = int(e->stored_dims());
  a->coordinates = ToVector(e->coordinates());
  const s::Graph* g = root.graph();
  a->offsets = ToVector(g->offsets());
  a->neighbours = ToVector(g->neighbours());
  a->transition_cost = ToVector(g->transition_cost());
  a->max_path_frames = root.paths()->max_path_frames();
  a->good_threshold = root.thresholds()->good();
  a->abrupt_threshold = root.thresholds()->abrupt();
  a->threshold_rule = root.thresholds()->rule() ? root.thresholds()->rule()->str() : "";
  if (format4) {
    a->anchor = static_cast<AnchorMode>(root.params()->anchor());
    a->continuity_weight = root.params()->continuity_weight();
    a->continuity = ToVector(g->continuity());
    a->path_cost = ToVector(g->path_cost());
  }
}

// Format 4's directed graph fields for an older asset, whose tables minimise the embedding
// weights alone (continuity weight 0). The continuity error D(next(a), b) is known where the
// graph holds it: 0 when b is next(a), the cost of the edge next(a) - b when there is one, D(a, b)
// at the end of a clip (which does not loop: older clips have no loop flag); NaN otherwise.
void FillDirectedFields(AssetContents* a) {
  a->path_cost = a->embedding_weight;
  a->continuity_weight = 0.0f;
  a->continuity.assign(a->neighbours.size(), std::numeric_limits<float>::quiet_NaN());
  a->ValidateExceptPaths();  // the indices below are then in range
  const std::size_t n = a->frames.size();
  for (std::size_t from = 0; from < n; ++from) {
    const FrameInfo& f = a->frames[from];
    const bool last = f.index_in_clip + 1 >= a->clips[std::size_t(f.clip)].frame_count;
    for (std::uint32_t e = a->offsets[from]; e < a->offsets[from + 1]; ++e) {
      const std::uint32_t to = a->neighbours[e];
      if (last) {
        a->continuity[e] = a->transition_cost[e];
      } else if (to == from + 1) {
        a->continuity[e] = 0.0f;
      } else if (const long next_edge = FindEdge(*a, int(from + 1), int(to)); next_edge >= 0) {
        a->continuity[e] = a->transition_cost[std::size_t(next_edge)];
      }
    }
  }
}

// The first moves of a format 1 to 4 asset as a FirstMoveTable; throws Error (unprefixed).
void ReadLegacyPaths(const s::PathTables& paths, std::uint32_t version, AssetContents* a) {
  if (version == 1) {
    // Format 1 stored the raw N x N table; compress it as a bake would, over a checked graph.
    a->ValidateExceptPaths();
    a->first_moves = CompressFirstMoves(
        a->offsets, a->neighbours, ToVector(paths.first_move()),
        RankFrames(a->offsets, a->neighbours, a->embedding_weight, kDefaultFrameOrder));
    return;
  }
  a->first_moves.target_rank = ToVector(paths.target_rank());
  a->first_moves.edge_bits = paths.edge_bits();
  a->first_moves.step_slack = paths.step_slack();
  if (version == 3 || version == 4) {
    if (!paths.row_starts() || !paths.rows()) throw Error("paths.rows: missing");
    UnpackRows(ToVector(paths.row_starts()), paths.rows()->data(), paths.rows()->size(),
               &a->first_moves);
    return;
  }
  a->first_moves.row_offsets = ToVector(paths.row_offsets());
  if (!paths.runs()) throw Error("paths.runs: missing");
  UnpackRuns(paths.runs()->data(), paths.runs()->size(), paths.run_bytes(), &a->first_moves);
}

// Formats 1 to 4: the FlatBuffers verifier, the fields, then Validate (the runtime's semantic
// checks do not run on these, so Validate is what keeps a bad table out of the rewritten file).
AssetContents ParseLegacyAsset(const std::string& bytes, const std::string& name) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  flatbuffers::Verifier verifier(data, bytes.size());
  if (!s::VerifyAssetBuffer(verifier)) {
    throw Error(name + ": corrupt .ctex asset (FlatBuffers verification failed)");
  }
  const s::Asset* root = s::GetAsset(data);
  AssetContents a;
  a.format_version = root->format_version();  // 1 to 4: the runtime said older, and not 0
  ReadLegacyFields(*root, name, &a);
  try {
    if (a.format_version < 4) FillDirectedFields(&a);
    ReadLegacyPaths(*root->paths(), a.format_version, &a);
    a.Validate();
  } catch (const Error& error) {
    throw Error(name + ": corrupt .ctex asset (" + error.what() + ")");
  }
  return a;
}

// Format 5 is format 6 without made frames (every field 6 added is optional and absent in a
// format 5 file): read through the runtime as the current format, with the version field of a
// copy of the bytes rewritten, so every semantic check of the current reader runs on it.
AssetContents ParseFormatFiveAsset(const std::string& bytes, const std::string& name) {
  static_assert(kFormatVersion == 6, "format 5 reads as format 6 without made frames");
  std::string copy = bytes;
  const auto* data = reinterpret_cast<const std::uint8_t*>(copy.data());
  const auto* table = flatbuffers::GetRoot<flatbuffers::Table>(data);
  const std::uint8_t* field = table->GetAddressOf(s::Asset::VT_FORMAT_VERSION);
  if (field == nullptr) throw Error(name + ": corrupt .ctex asset (format_version missing)");
  const std::uint32_t current = kFormatVersion;
  std::memcpy(copy.data() + (field - data), &current, sizeof current);
  AssetContents a = ParseAssetBytes(copy, name);
  if (a.MadeFrameCount() > 0) {
    throw Error(name + ": corrupt .ctex asset (a format 5 asset with made frames)");
  }
  a.format_version = 5;
  return a;
}

}  // namespace

AssetContents ReadAssetForUpgrade(const std::string& path) {
  const std::string bytes = internal::ReadAssetFile(path);
  // The runtime tells the formats apart (it reads the version before verifying the rest) and
  // reads the current one; only an older format comes here instead of failing.
  std::vector<std::uint32_t> aligned((bytes.size() + 3) / 4);
  if (!bytes.empty()) std::memcpy(aligned.data(), bytes.data(), bytes.size());
  ctex::Asset asset;
  const ctex::Status status = asset.Open(aligned.data(), bytes.size());
  if (status.Code() == ctex::StatusCode::kOlderFormat) {
    // Open read the version from a verified root table before it said older.
    const std::uint32_t version = flatbuffers::GetRoot<flatbuffers::Table>(
                                      reinterpret_cast<const std::uint8_t*>(aligned.data()))
                                      ->GetField<std::uint32_t>(s::Asset::VT_FORMAT_VERSION, 0);
    if (version == 5) return ParseFormatFiveAsset(bytes, path);
    return ParseLegacyAsset(bytes, path);
  }
  // The current format (or a file that is none): exactly as ReadAsset reads it.
  return ParseAssetBytes(bytes, path);
}

}  // namespace ctex::bake
