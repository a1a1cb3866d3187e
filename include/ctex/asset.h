// SPDX-License-Identifier: MIT
#pragma once

#include <glm/vec2.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "ctex/export.h"
#include "ctex/first_move_rows.h"
#include "ctex/status.h"

namespace ctex {

/// The .ctex format version: the only one this runtime reads and the one ctex-bake writes
/// (schemas/ctex.fbs; what each version changed is docs/FORMAT.md, "Version policy"). Assets of a
/// newer version are refused with StatusCode::kNewerFormat, of an older one with
/// StatusCode::kOlderFormat: `ctex-bake upgrade` rewrites those.
inline constexpr std::uint32_t kFormatVersion = 6;

/// Which point of each frame the runtime holds in place across jumps (FrameRecord::anchor).
enum class AnchorMode : std::uint8_t {
  kCentroid,  ///< the coverage-weighted centroid (the paper, 3.5.1)
  kGround,    ///< the ground point: bottom centre of the coverage, for sets drawn on a baseline
  kPivot,     ///< a fixed point given at bake, the same in every frame's source pixels
};

/// The mode's name, as `ctex-bake bake --pivot` takes it and `info` prints it: "centroid",
/// "ground" or "pivot" (the --pivot value is then X,Y); static, never null.
CTEX_API const char* AnchorModeName(AnchorMode mode);

/// How much Asset::Open checks. Both levels make every later query memory-safe and bounded; they
/// differ in how much of the first-move table is vouched for at load.
enum class Verification : std::uint8_t {
  /// Identifier, version, FlatBuffers verifier and every semantic check linear in the asset's size:
  /// indices in range, CSR consistent and symmetric, clips contiguous, finite measures, table
  /// sizes, and every row of the compressed first moves (each run names an edge of its source:
  /// O(N + E + runs)). Walks are bounded by max_path_frames.
  kStructure,
  /// kStructure plus every one of the N x N first moves walked: every walk reaches its target
  /// within max_path_frames (no cycles, no dead ends). O(N^2 x lookup) time, O(N) scratch.
  kFull,
};

/// How a transition between two frames looks by its cost (paper 3.5.2).
enum class TransitionQuality : std::uint8_t {
  kGood,     ///< cost < good
  kInspect,  ///< good <= cost <= abrupt, or the cost is unknown (NaN)
  kAbrupt,   ///< cost > abrupt
};

/// Transition-cost thresholds, in the units of the asset's metric. Valid when both are finite and
/// good <= abrupt.
struct Thresholds {
  float good = 0.0f;
  float abrupt = 0.0f;
};

/// The quality's lower-case name, "good", "inspect" or "abrupt" (a static string).
inline const char* TransitionQualityName(TransitionQuality quality) {
  switch (quality) {
    case TransitionQuality::kGood:
      return "good";
    case TransitionQuality::kInspect:
      return "inspect";
    case TransitionQuality::kAbrupt:
      return "abrupt";
  }
  return "?";
}

/// The quality of a transition of `cost` under `thresholds`; a NaN cost is kInspect.
inline TransitionQuality Classify(float cost, const Thresholds& thresholds) {
  if (std::isnan(cost)) return TransitionQuality::kInspect;
  if (cost < thresholds.good) return TransitionQuality::kGood;
  if (cost > thresholds.abrupt) return TransitionQuality::kAbrupt;
  return TransitionQuality::kInspect;
}

/// A half-open box [x0, x1) x [y0, y1) in source pixels.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// One clip of the asset: frames [first_frame, first_frame + frame_count). The string views point
/// into the asset's bytes.
struct ClipRecord {
  std::string_view name;
  std::string_view origin;  ///< the folder or file the clip came from; may be empty
  int first_frame = 0;
  int frame_count = 0;
  float fps = 0.0f;  ///< frames per second, > 0
  /// The clip is a cycle: its last frame leads back to its first (NextFrame wraps).
  bool loops = false;
  /// The clip's frames are drawn scaled by this (> 0): a clip drawn at another scale than the
  /// rest shows the character at the same size as they do. 1 = as drawn.
  float draw_scale = 1.0f;
};

/// What the baker measured about one frame. Source-pixel coordinates of the frame's own image:
/// origin at the top-left corner, pixel (x, y)'s centre at (x + 0.5, y + 0.5), y down.
///
/// A made frame (an inbetween the bake drew, `made` true, Asset::IsMade) is in no clip: its
/// index_in_clip and source_file are -1 (its pixels are only in the atlas), its velocity is 0, and
/// `clip` is the clip of the frame its step leaves, whose fps, draw scale and alignment
/// (Asset::ClipShift) it is shown with. Its coordinates are those of its own canvas.
struct FrameRecord {
  int clip = 0;           ///< index into the asset's clips (made frames: see above)
  int index_in_clip = 0;  ///< 0-based; frame == Clip(clip).first_frame + index_in_clip; -1: made
  int source_file = 0;    ///< index into the asset's source files; -1 for a made frame
  int subimage = 0;       ///< frame inside a multi-frame file, 0 for stills
  int source_width = 0;
  int source_height = 0;
  glm::vec2 centroid{0.0f};   ///< coverage-weighted centroid, source pixels
  glm::vec2 velocity{0.0f};   ///< centroid velocity, source pixels per frame
  float pixel_volume = 0.0f;  ///< sum of coverage (mask area), source pixels, >= 0
  PixelBox bounds;            ///< bounding box of the mask
  /// The point held in place across jumps (Asset::Anchor() says which), source pixels.
  glm::vec2 anchor{0.0f};
  bool made = false;  ///< made by the bake (an inbetween), not drawn
};

/// A step a -> b of the graph with made inbetweens (format 6, docs/INBETWEENS.md): where a path
/// takes it, Resequence and the Player show a, first_frame, ..., first_frame + frame_count - 1, b.
struct MadeStepRecord {
  int from = -1;         ///< a, a drawn frame
  int to = -1;           ///< b, a drawn frame, a graph neighbour of a
  int first_frame = -1;  ///< the first made frame, as a frame index (>= FrameCount())
  int frame_count = 0;   ///< made frames, [1, 64]
  /// The cost of the step from the last made frame into b, units of the metric (the steps into
  /// the made frames: Asset::TransitionCost).
  float exit_cost = 0.0f;
};

/// Where a frame is drawn from: a rect of one atlas page (Asset::Sprite). To draw the frame of a
/// SpriteState `s` (ctex/player.h) as one quad, in the object's source-pixel space (y down):
///
///     top-left     = s.position - s.scale * origin
///     size         = s.scale * (width, height)
///     texture      = page `page`, from uv0 (top-left) to uv1 (bottom-right)
///
/// which is the Player's formula (source pixel x lands at position + scale * (x - anchor)) for
/// the rect's pixels, since the rect holds source pixels [trim_x, trim_x + width) x [trim_y,
/// trim_y + height) and origin = anchor - (trim_x, trim_y). docs/ENGINES.md has the picture.
struct SpriteRect {
  int page = -1;     ///< index of the atlas page; -1 when the asset has no atlas (or out of range)
  int x = 0, y = 0;  ///< the rect's top-left corner, page pixels
  int width = 0, height = 0;   ///< the rect's size, pixels (>= 1 when page >= 0)
  int trim_x = 0, trim_y = 0;  ///< where the rect's top-left corner is in the source canvas
  int source_width = 0, source_height = 0;  ///< the untrimmed source canvas
  glm::vec2 uv0{0.0f};  ///< (x, y) / page size: the rect's top-left corner in texture units
  glm::vec2 uv1{0.0f};  ///< (x + width, y + height) / page size: its bottom-right corner
  /// The frame's anchor (FrameRecord::anchor) relative to the rect's top-left corner, pixels:
  /// the point of the quad that lands on SpriteState::position.
  glm::vec2 origin{0.0f};
};

/// One atlas page: an RGBA PNG, beside the asset (`name`, relative to the asset's folder) or
/// embedded in it (`png`, the file's bytes inside the asset's).
struct AtlasPageRecord {
  std::string_view name;  ///< file name, no folders; never empty
  int width = 0, height = 0;
  std::span<const std::byte> png;  ///< the embedded PNG file; empty when the page is beside
};

/// How the atlas pages were packed (docs/FORMAT.md, "Atlas").
struct AtlasInfo {
  int page_count = 0;          ///< 0 when the asset has no atlas
  int padding = 0;             ///< transparent pixels around each rect (beyond the extrusion)
  int extrude = 0;             ///< pixels each rect's edge is repeated outward, against bleeding
  bool premultiplied = false;  ///< page colours are premultiplied by alpha
  bool power_of_two = false;   ///< page sides are powers of two
  int max_page_size = 0;       ///< the largest page side the bake allowed
};

/// An authored event on a frame (`ctex-bake bake --event Run:3=footstep`): delivered by the
/// Player once each time the frame is shown. Layout of the asset's FrameEvent.
struct FrameEventRecord {
  std::uint32_t frame = 0;  ///< the frame it is on
  std::uint32_t name = 0;   ///< index of its name (Asset::EventName)
};

/// A read-only, verified view of .ctex bytes. It never copies: the bytes stay owned by the caller
/// (loaded or memory-mapped by the engine) and must outlive the Asset and everything built on it
/// (paths, players). Cheap to copy (a handful of pointers). Every const member may be called from
/// any number of threads at once.
class CTEX_API Asset {
 public:
  Asset() = default;

  /// Opens `bytes` (the whole .ctex file) after checking, in order: size and 4-byte alignment of
  /// `bytes.data()`, the "CTEX" identifier (kNotAsset), the format version (kNewerFormat above
  /// kFormatVersion, kOlderFormat below it, kCorrupt for 0; read from the root table alone, so it
  /// is reported even when the rest does not verify), the FlatBuffers verifier (kMalformed), then
  /// semantic checks at the chosen level (kCorrupt). Does not allocate, except O(N) scratch during
  /// a kFull check (kOutOfMemory if that fails); uses 8 KiB of stack. On failure the Asset is left
  /// closed. The default level, kStructure, is linear in the asset's size (well under 1 ms for 2000
  /// frames, see docs/benchmarks.md); kFull walks all N^2 first moves (about 0.1 s for 2000
  /// frames), for tools and pipelines that want every path vouched for at load.
  Status Open(std::span<const std::byte> bytes,
              Verification verification = Verification::kStructure);
  /// Open over `size` bytes at `data`.
  Status Open(const void* data, std::size_t size,
              Verification verification = Verification::kStructure);
  /// Forgets the bytes; the Asset is closed. The caller still owns them.
  void Close() { *this = Asset(); }

  bool IsOpen() const { return frame_count_ > 0; }
  /// The bytes the asset views (empty when closed).
  std::span<const std::byte> Bytes() const { return {bytes_, size_}; }

  /// Number of drawn frames N, in [1, 65535]; 0 when closed. Every table, clip, path, FindFrame
  /// and Wander is over these; the made frames come after them.
  int FrameCount() const { return frame_count_; }
  /// Number of made frames M (format 6: inbetweens the bake drew, docs/INBETWEENS.md), frames
  /// N .. N + M - 1; 0 for an asset without them.
  int MadeFrameCount() const { return made_frame_count_; }
  /// N + M: every frame index a SequenceFrame or SpriteState may show is below this.
  int ShownFrameCount() const { return frame_count_ + made_frame_count_; }
  /// True when `frame` is a made frame, in [N, N + M).
  bool IsMade(int frame) const {
    return frame >= frame_count_ && frame - frame_count_ < made_frame_count_;
  }
  /// The steps with made inbetweens, MadeStep(i) for i in [0, MadeStepCount()), sorted by
  /// (from, to).
  int MadeStepCount() const { return made_step_count_; }
  /// Step `index`; a default record (from -1) when out of range.
  MadeStepRecord MadeStep(int index) const;
  /// The index of the made step from -> to, -1 when the step has none. O(log steps), no
  /// allocation.
  int FindMadeStep(int from, int to) const;
  /// The index of the made step `frame` belongs to, -1 when it is not a made frame. O(1).
  int MadeStepOf(int frame) const;
  /// The most made frames any one step has (0 without them).
  int MaxMadeFramesPerStep() const { return max_made_per_step_; }
  int ClipCount() const { return clip_count_; }
  int SourceFileCount() const { return source_file_count_; }
  /// kFormatVersion when open (no other version opens), 0 when closed.
  std::uint32_t FormatVersion() const { return format_version_; }
  /// "ctex-bake <version>" or whatever wrote the asset; may be empty.
  std::string_view Generator() const;

  /// Clip `clip` in [0, ClipCount()); a default ClipRecord when out of range.
  ClipRecord Clip(int clip) const;
  /// Frame `frame` in [0, ShownFrameCount()) (made frames as FrameRecord says); a default
  /// FrameRecord when out of range.
  FrameRecord Frame(int frame) const;
  /// Source file name `index` in [0, SourceFileCount()); empty when out of range. Relative to
  /// the asset's folder ('/'-separated); a rendered model's frames name the model file.
  std::string_view SourceFile(int index) const;

  /// The index of the clip named `name` (exact, case-sensitive), -1 when there is none. O(clips).
  int FindClip(std::string_view name) const;
  /// The frame `name` names: "clip:index" (index 0-based within the clip; the last ':' splits, so
  /// a clip name may hold one) or a global frame index in decimal ("42"). -1 when it names none:
  /// no such clip, an index out of range, or not of either form. Allocates nothing.
  int FindFrame(std::string_view name) const;

  /// The atlas pages: their count and how they were packed (page_count 0: no atlas).
  AtlasInfo Atlas() const { return atlas_info_; }
  /// Atlas page `page` in [0, Atlas().page_count); a default record when out of range.
  AtlasPageRecord AtlasPage(int page) const;
  /// Where `frame` (in [0, ShownFrameCount()): made frames too) is drawn from (see SpriteRect);
  /// page -1 when the asset has no atlas or the frame is out of range. O(1), no allocation.
  SpriteRect Sprite(int frame) const;

  /// Authored event names, unique and non-empty: EventName(i) for i in [0, EventNameCount()).
  int EventNameCount() const { return event_name_count_; }
  std::string_view EventName(int index) const;
  /// The index of the event named `name`, -1 when there is none. O(names).
  int FindEvent(std::string_view name) const;
  /// The authored events on `frame` (sorted by name index; empty for none or out of range).
  /// O(log events), no allocation.
  std::span<const FrameEventRecord> FrameEvents(int frame) const;
  /// Every authored event, sorted by frame then name.
  std::span<const FrameEventRecord> AllFrameEvents() const {
    return {frame_events_, std::size_t(frame_event_count_)};
  }

  /// Frames on the longest shortest path, both ends included, in [1, N]: a FindPath buffer of this
  /// many entries always suffices.
  int MaxPathFrames() const { return max_path_frames_; }
  /// The baked thresholds (good <= abrupt, both finite).
  Thresholds DefaultThresholds() const { return thresholds_; }
  /// How the baker derived the thresholds, or "given"; may be empty.
  std::string_view ThresholdRule() const;

  /// The graph neighbours of `frame`, ascending, without `frame` itself; empty when out of range.
  std::span<const std::uint32_t> Neighbours(int frame) const {
    if (frame < 0 || frame >= frame_count_) return {};
    return {neighbours_ + offsets_[frame], neighbours_ + offsets_[frame + 1]};
  }
  /// The transition costs of Neighbours(frame), same order; units of the asset's metric, >= 0.
  std::span<const float> NeighbourCosts(int frame) const {
    if (frame < 0 || frame >= frame_count_) return {};
    return {costs_ + offsets_[frame], costs_ + offsets_[frame + 1]};
  }
  /// Position of `to` in Neighbours(from), or -1 when they are not joined (or out of range).
  /// O(log degree).
  int EdgeIndex(int from, int to) const;
  /// The transition cost of the edge from `from` to `to`; NaN when they are not joined. For the
  /// steps of a made step (a -> m_1, m_k -> m_k+1, m_n -> b), the cost the bake measured for it.
  float TransitionCost(int from, int to) const;
  /// The continuity errors of Neighbours(frame), same order: for the step frame -> b,
  /// D(NextFrame(frame), b), the frame distance between b and the frame drawn after `frame`
  /// (docs/PATHS.md), 0 when b is that frame; directed, units of the metric, >= 0, or NaN when
  /// not known (an asset upgraded from format 3).
  std::span<const float> NeighbourContinuity(int frame) const {
    if (frame < 0 || frame >= frame_count_) return {};
    return {continuity_ + offsets_[frame], continuity_ + offsets_[frame + 1]};
  }
  /// The directed step weights of Neighbours(frame) that the first-move tables minimise
  /// (embedding units, finite, >= 0): the manifold cost plus ContinuityWeight() times the
  /// continuity error, scaled as docs/PATHS.md says.
  std::span<const float> NeighbourPathCosts(int frame) const {
    if (frame < 0 || frame >= frame_count_) return {};
    return {path_costs_ + offsets_[frame], path_costs_ + offsets_[frame + 1]};
  }
  /// The continuity error of the step from -> to (NeighbourContinuity); for a step that is not
  /// an edge, 0 when `to` is NextFrame(from), TransitionCost for the steps of a made step, NaN
  /// otherwise.
  float ContinuityCost(int from, int to) const;
  /// The frame drawn after `frame` in its clip: frame + 1; at the clip's last frame its first
  /// frame when the clip loops, otherwise -1. For a made frame the next made frame of its step,
  /// -1 after the last (the step into b is placed as a jump). -1 when out of range.
  int NextFrame(int frame) const;
  /// The weight of the continuity error in the path cost the tables were baked with (0: the
  /// paper's paths, which minimise the manifold cost alone).
  float ContinuityWeight() const { return continuity_weight_; }
  /// Which point FrameRecord::anchor holds.
  AnchorMode Anchor() const { return anchor_mode_; }
  /// Clip alignment, source pixels: R - O(clip), where O(clip) is the mean anchor over the
  /// clip's frames and R the frame-count-weighted mean of all clips' O (the mean anchor over
  /// every frame, computed at Open). Clips whose frames sit at different places in their canvases
  /// (a clip drawn on a smaller canvas than the rest, say) are drawn with their anchors moved
  /// by this, so at rest every clip's typical anchor lands on the same point R (for ground anchors
  /// the feet of every clip on one ground line), each clip keeping its own drawn motion around it.
  /// Zero for a one-clip asset, a clip out of range or a closed asset. O(frames of the clip), no
  /// allocation.
  glm::vec2 ClipShift(int clip) const;

  /// The first move: the next frame from `from` toward `to` as baked; `to` when they are equal,
  /// `from` itself when `to` cannot be reached, -1 when an index is out of range. Otherwise always
  /// a neighbour of `from` (Open checks every row). O(target's bucket / 64 + runs in the bucket),
  /// about 20 ns at 20000 frames. A walk may still cycle unless the asset was opened at kFull:
  /// FindPath bounds it; callers walking it themselves must too.
  int FirstMove(int from, int to) const {
    if (from < 0 || from >= frame_count_ || to < 0 || to >= frame_count_) return -1;
    if (from == to) return to;
    const std::uint32_t edge =
        detail::RowEdge(rows_ + row_starts_[from], frame_count_, edge_bits_, target_rank_[to]);
    return edge >= edge_mask_ ? from : int(neighbours_[offsets_[from] + edge]);
  }
  /// Bytes of the first-move tables as stored (ranks, row starts and the rows), and the number of
  /// runs in all rows.
  std::size_t FirstMoveBytes() const { return first_move_bytes_; }
  std::size_t FirstMoveRuns() const { return run_count_; }
  /// The most a walked step may cost above the shortest, in embedding units (0: every walk is a
  /// shortest path). A walk of h steps costs at most shortest + h x this.
  float StepSlack() const { return step_slack_; }

  /// The embedding dimension used for paths, and the stored coordinates (N x StoredDimensions(),
  /// row-major; may be empty if the asset stores none).
  int EmbeddingDimension() const { return embedding_dimension_; }
  int StoredDimensions() const { return stored_dimensions_; }
  std::span<const float> EmbeddingCoordinates() const {
    return {coordinates_, coordinates_ ? std::size_t(frame_count_) * stored_dimensions_ : 0};
  }

 private:
  float MadeStepCost(int from, int to) const;  // the steps into, within and out of a made step

  const std::byte* bytes_ = nullptr;
  std::size_t size_ = 0;
  const void* root_ = nullptr;    // ctex::schema::Asset
  const void* frames_ = nullptr;  // ctex::schema::FrameRecord[N]
  const std::uint32_t* offsets_ = nullptr;
  const std::uint32_t* neighbours_ = nullptr;
  const float* costs_ = nullptr;
  const float* continuity_ = nullptr;
  const float* path_costs_ = nullptr;
  const void* anchors_ = nullptr;  // ctex::schema::Vec2[N]
  const void* sprites_ = nullptr;  // ctex::schema::Sprite[N], null without an atlas
  const FrameEventRecord* frame_events_ = nullptr;
  const void* made_steps_ = nullptr;   // ctex::schema::MadeStep[steps]
  const void* made_frames_ = nullptr;  // ctex::schema::MadeFrame[M]
  int made_step_count_ = 0;
  int made_frame_count_ = 0;
  int max_made_per_step_ = 0;
  int frame_event_count_ = 0;
  int event_name_count_ = 0;
  AtlasInfo atlas_info_;
  float continuity_weight_ = 0.0f;
  AnchorMode anchor_mode_ = AnchorMode::kCentroid;
  double anchor_mean_x_ = 0.0, anchor_mean_y_ = 0.0;  // R of ClipShift
  const std::uint16_t* target_rank_ = nullptr;
  const std::uint32_t* row_starts_ = nullptr;
  const std::uint8_t* rows_ = nullptr;
  std::uint32_t edge_bits_ = 0;
  std::uint32_t edge_mask_ = 0;  // also the "no move" edge
  std::size_t first_move_bytes_ = 0;
  std::size_t run_count_ = 0;
  float step_slack_ = 0.0f;
  const float* coordinates_ = nullptr;
  int frame_count_ = 0;
  int clip_count_ = 0;
  int source_file_count_ = 0;
  int max_path_frames_ = 0;
  int embedding_dimension_ = 0;
  int stored_dimensions_ = 0;
  std::uint32_t format_version_ = 0;
  Thresholds thresholds_;
};

/// A read-only memory map of a whole file. Move-only; unmaps on destruction.
class CTEX_API MappedFile {
 public:
  MappedFile() = default;
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  /// Maps `path` read-only (kIoError when it cannot be opened, stat'ed or mapped; an empty file
  /// maps to empty bytes). Closes any previous mapping first. The bytes are page-aligned when
  /// mapped, at least 16-byte aligned in the read fallback (CTEX_NO_MMAP, or no <sys/mman.h>).
  Status Open(const char* path);
  void Close();
  std::span<const std::byte> Bytes() const { return {data_, size_}; }

 private:
  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

/// A .ctex file opened by memory-mapping it: the MappedFile owning the bytes and the Asset viewing
/// them. Move-only (moving keeps the mapping, so Assets copied out stay valid while it lives).
class CTEX_API AssetFile {
 public:
  /// Maps `path` and opens it as an asset; on failure both are closed and the status says why
  /// (kIoError for the file, otherwise Asset::Open's status).
  Status Open(const char* path, Verification verification = Verification::kStructure);
  void Close();
  const Asset& Get() const { return asset_; }

 private:
  MappedFile file_;
  Asset asset_;
};

}  // namespace ctex
