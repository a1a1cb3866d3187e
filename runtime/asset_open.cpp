// SPDX-License-Identifier: MIT
// Asset::Open: the verification of an asset's bytes, one named step per check of docs/FORMAT.md,
// "Verification order" (identifier, version, FlatBuffers verifier, semantic checks, first-move
// walks), then the view the accessors (asset.cpp) read.
#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>

#include "allocate.h"
#include "ctex/asset.h"
#include "ctex/ctex_generated.h"

namespace ctex {

static_assert(std::endian::native == std::endian::little,
              "the runtime reads FlatBuffers vectors in place and needs a little-endian host");

namespace {

namespace fbs = ctex::schema;

// The largest source canvas side Open accepts, pixels.
constexpr std::uint32_t kMaxCanvasSide = 1u << 20;

constexpr Status Corrupt(const char* message) {
  return Status(StatusCode::kCorrupt, message);
}

bool Finite(float v) {
  return std::isfinite(v);
}
bool Finite(const fbs::Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

// A frame's bounding box lies on its canvas, corners in order: engines cull and hit-test with it,
// and one flipped byte could put it millions of pixels off.
bool BoxOnCanvas(const fbs::Box& box, std::uint32_t width, std::uint32_t height) {
  return box.x0() >= 0 && box.y0() >= 0 && box.x0() <= box.x1() && box.y0() <= box.y1() &&
         std::int64_t(box.x1()) <= std::int64_t(width) &&
         std::int64_t(box.y1()) <= std::int64_t(height);
}

// Reads format_version from the root table alone, verifying only what that read touches.
Status ReadFormatVersion(const std::uint8_t* data, std::size_t size, std::uint32_t* version) {
  flatbuffers::Verifier verifier(data, size);
  if (!verifier.VerifyAlignment(0, sizeof(flatbuffers::uoffset_t)) ||
      !verifier.Verify<flatbuffers::uoffset_t>(0)) {
    return Status(StatusCode::kMalformed, "malformed asset: no root table offset");
  }
  const auto* table = flatbuffers::GetRoot<flatbuffers::Table>(data);
  // GetRoot only adds the offset; VerifyTableStart checks the table and its vtable are in bounds.
  if (!table->VerifyTableStart(verifier) ||
      !table->VerifyField<std::uint32_t>(verifier, fbs::Asset::VT_FORMAT_VERSION, 4)) {
    return Status(StatusCode::kMalformed, "malformed asset: root table out of bounds");
  }
  *version = table->GetField<std::uint32_t>(fbs::Asset::VT_FORMAT_VERSION, 0);
  return Status();
}

template <typename T>
bool SizeIs(const flatbuffers::Vector<T>* v, std::size_t n) {
  return v != nullptr && v->size() == n;
}

static_assert(sizeof(FrameEventRecord) == sizeof(fbs::FrameEvent) &&
                  offsetof(FrameEventRecord, name) == 4,
              "FrameEventRecord must have the layout of the schema's FrameEvent");

// A page name is a plain file name: no folder, not "." or "..", no NUL.
bool IsPlainFileName(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    if (c == '/' || c == '\\' || c == '\0') return false;
  }
  return true;
}

// Pages of sane sizes with plain names; every sprite a non-empty rect inside its page, and inside
// its frame's canvas once placed at its trim offset.
Status VerifyAtlas(const fbs::Atlas* atlas, const flatbuffers::Vector<const fbs::Sprite*>* sprites,
                   const flatbuffers::Vector<const fbs::FrameRecord*>* frames,
                   const flatbuffers::Vector<const fbs::MadeFrame*>* made, std::size_t n) {
  constexpr std::uint32_t kMaxPageSide = 1u << 16;
  const auto* pages = atlas->pages();
  if (pages->size() == 0 || pages->size() > n) {
    return Corrupt("atlas.pages: none, or more pages than frames");
  }
  for (const fbs::AtlasPage* page : *pages) {
    if (!IsPlainFileName(page->name()->string_view())) {
      return Corrupt("atlas.pages: a page name is empty or not a plain file name");
    }
    if (page->width() < 1 || page->height() < 1 || page->width() > kMaxPageSide ||
        page->height() > kMaxPageSide) {
      return Corrupt("atlas.pages: a page size is outside [1, 65536]");
    }
  }
  if (atlas->padding() > 1024 || atlas->extrude() > 1024) {
    return Corrupt("atlas: padding or extrude above 1024");
  }
  const std::size_t made_count = made ? made->size() : 0;
  if (sprites->size() != n + made_count) {
    return Corrupt("sprites: not one per frame (drawn and made)");
  }
  for (std::size_t i = 0; i < n + made_count; ++i) {
    const fbs::Sprite* sprite = sprites->Get(flatbuffers::uoffset_t(i));
    if (sprite->page() >= pages->size()) return Corrupt("sprites: page out of range");
    const fbs::AtlasPage* page = pages->Get(sprite->page());
    const std::uint64_t x1 = std::uint64_t(sprite->x()) + sprite->width();
    const std::uint64_t y1 = std::uint64_t(sprite->y()) + sprite->height();
    if (sprite->width() < 1 || sprite->height() < 1 || x1 > page->width() || y1 > page->height()) {
      return Corrupt("sprites: a rect is empty or outside its page");
    }
    std::int64_t canvas_width = 0, canvas_height = 0;
    if (i < n) {
      const fbs::FrameRecord* f = frames->Get(flatbuffers::uoffset_t(i));
      canvas_width = f->source_width(), canvas_height = f->source_height();
    } else {
      const fbs::MadeFrame* m = made->Get(flatbuffers::uoffset_t(i - n));
      canvas_width = m->source_width(), canvas_height = m->source_height();
    }
    const std::int64_t tx1 = std::int64_t(sprite->trim_x()) + sprite->width();
    const std::int64_t ty1 = std::int64_t(sprite->trim_y()) + sprite->height();
    if (sprite->trim_x() < 0 || sprite->trim_y() < 0 || tx1 > canvas_width || ty1 > canvas_height) {
      return Corrupt("sprites: a trimmed rect is outside its frame's source canvas");
    }
  }
  return Status();
}

Status VerifyEvents(const flatbuffers::Vector<flatbuffers::Offset<flatbuffers::String>>* names,
                    const flatbuffers::Vector<const fbs::FrameEvent*>* events, std::size_t n) {
  const std::size_t name_count = names ? names->size() : 0;
  if (names) {
    // Unique: sorted copies would allocate; names are few (authored), so compare pairwise up to
    // a bound that keeps Open linear in practice.
    if (name_count > 4096) return Corrupt("event_names: more than 4096 names");
    for (std::size_t i = 0; i < name_count; ++i) {
      const std::string_view a = names->Get(flatbuffers::uoffset_t(i))->string_view();
      if (a.empty()) return Corrupt("event_names: an empty name");
      for (std::size_t j = 0; j < i; ++j) {
        if (names->Get(flatbuffers::uoffset_t(j))->string_view() == a) {
          return Corrupt("event_names: a name given twice");
        }
      }
    }
  }
  if (!events) return Status();
  if (events->size() > 0 && name_count == 0) return Corrupt("frame_events: events without names");
  for (std::size_t i = 0; i < events->size(); ++i) {
    const fbs::FrameEvent* e = events->Get(flatbuffers::uoffset_t(i));
    if (e->frame() >= n) return Corrupt("frame_events: frame out of range");
    if (e->name() >= name_count) return Corrupt("frame_events: name out of range");
    if (i > 0) {
      const fbs::FrameEvent* p = events->Get(flatbuffers::uoffset_t(i - 1));
      if (p->frame() > e->frame() || (p->frame() == e->frame() && p->name() >= e->name())) {
        return Corrupt("frame_events: not sorted by frame then name, or an event given twice");
      }
    }
  }
  return Status();
}

// All first moves: every walk ends at its target within max_path_frames. Each move is already a
// neighbour of its source or the unreachable sentinel, the source itself (VerifyRows).
Status VerifyFirstMoves(const Asset& asset) {
  const int n = asset.FrameCount();
  const int max_frames = asset.MaxPathFrames();
  constexpr std::int32_t kUnknown = -1, kOnStack = -2, kUnreachable = -3;
  std::unique_ptr<std::int32_t[]> depth = internal::AllocateArray<std::int32_t>(std::size_t(n));
  std::unique_ptr<std::int32_t[]> stack = internal::AllocateArray<std::int32_t>(std::size_t(n));
  if (!depth || !stack) {
    return Status(StatusCode::kOutOfMemory, "out of memory verifying first moves");
  }
  for (int t = 0; t < n; ++t) {
    std::fill_n(depth.get(), n, kUnknown);
    depth[t] = 0;
    for (int s = 0; s < n; ++s) {
      if (depth[s] != kUnknown) continue;
      int top = 0;
      int cur = s;
      std::int32_t reached;
      for (;;) {
        const int next = asset.FirstMove(cur, t);
        if (next == cur) {  // the sentinel: no path from cur to t
          reached = kUnreachable;
          depth[cur] = kUnreachable;
          break;
        }
        depth[cur] = kOnStack;
        stack[top++] = cur;
        if (depth[next] == kOnStack) {
          return Corrupt("paths.first_move: a walk toward a target cycles");
        }
        if (depth[next] != kUnknown) {
          reached = depth[next];
          break;
        }
        cur = next;
      }
      if (reached == kUnreachable && top > 0) {
        return Corrupt(
            "paths.first_move: a first move leads to a frame that cannot reach the target");
      }
      while (top > 0) {
        const int f = stack[--top];
        ++reached;
        if (reached + 1 > max_frames) {
          return Corrupt("paths.max_path_frames: a path is longer than the bound");
        }
        depth[f] = reached;
      }
    }
  }
  return Status();
}

// edge_bits in [1, 16], step_slack finite and >= 0, target_rank a permutation.
Status VerifyRankAndFields(const Asset& asset, const fbs::PathTables* paths) {
  const std::uint32_t n = std::uint32_t(asset.FrameCount());
  const std::uint16_t* rank = paths->target_rank()->data();
  if (paths->edge_bits() < 1 || paths->edge_bits() > 16) {
    return Corrupt("paths.edge_bits: outside [1, 16]");
  }
  if (!std::isfinite(paths->step_slack()) || paths->step_slack() < 0.0f) {
    return Corrupt("paths.step_slack: negative or not finite");
  }
  std::uint64_t seen[65536 / 64] = {};  // N <= 65535 ranks, on the stack: Open does not allocate
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::uint32_t r = rank[t];
    if (r >= n) return Corrupt("paths.target_rank: a rank is out of range");
    if (seen[r / 64] >> (r % 64) & 1u) {
      return Corrupt("paths.target_rank: not a permutation of the frames");
    }
    seen[r / 64] |= std::uint64_t(1) << (r % 64);
  }
  return Status();
}

// The rank and fields as above, row_starts spanning the rows (and their padding), and
// every row well-formed (first_move_rows.h's DecodeRow) with each run naming an edge of its
// source or no move. After this every FirstMove is a neighbour or the source itself. Counts the
// runs into *run_count.
Status VerifyRows(const Asset& asset, const fbs::PathTables* paths, std::size_t* run_count) {
  if (Status s = VerifyRankAndFields(asset, paths); !s.IsOk()) return s;
  const std::uint32_t n = std::uint32_t(asset.FrameCount());
  const std::uint32_t* starts = paths->row_starts()->data();
  const std::uint8_t* rows = paths->rows()->data();
  const std::uint32_t edge_bits = paths->edge_bits();
  const std::uint32_t none = (1u << edge_bits) - 1u;
  const std::size_t size = paths->rows()->size();
  if (starts[0] != 0 || size < detail::kRowPaddingBytes ||
      starts[n] != size - detail::kRowPaddingBytes) {
    return Corrupt("paths.row_starts: do not span the rows and their padding");
  }
  *run_count = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    // Bounded by starts[n] too: a later descent would otherwise let this row run past the end.
    if (starts[s + 1] < starts[s] || starts[s + 1] > starts[n]) {
      return Corrupt("paths.row_starts: not ascending");
    }
    const std::uint32_t degree = std::uint32_t(asset.Neighbours(int(s)).size());
    // Edges 0..degree-1 must all differ from the all-ones "no move".
    if (degree > none) return Corrupt("paths.edge_bits: too narrow for a frame's edges");
    const std::uint8_t* row = rows + starts[s];
    const char* problem =
        detail::DecodeRow(row, starts[s + 1] - starts[s], n, edge_bits,
                          [degree, none](std::uint32_t, std::uint32_t edge) -> const char* {
                            return edge < degree || edge == none
                                       ? nullptr
                                       : "paths.rows: a first move is not an edge of its frame";
                          });
    if (problem) return Corrupt(problem);
    *run_count += detail::ReadRowHeader(row).runs;
  }
  return Status();
}

// ---- the steps of docs/FORMAT.md, "Verification order" -------------------------------------

// Steps 1 to 5: size, identifier, padding, alignment, format version.
Status VerifyEnvelope(const std::uint8_t* data, std::size_t size, std::uint32_t* out_version) {
  if (size < sizeof(flatbuffers::uoffset_t) + flatbuffers::kFileIdentifierLength) {
    return Status(StatusCode::kMalformed, "malformed asset: too small to be a .ctex file");
  }
  if (size >= FLATBUFFERS_MAX_BUFFER_SIZE) {
    return Status(StatusCode::kMalformed, "malformed asset: larger than 2 GiB");
  }
  if (!fbs::AssetBufferHasIdentifier(data)) {
    return Status(StatusCode::kNotAsset, "not a .ctex asset (file identifier is not CTEX)");
  }
  // A finished FlatBuffer is padded to its alignment (4 here): any other size was cut short.
  if (size % 4 != 0) {
    return Status(StatusCode::kMalformed,
                  "malformed asset: size is not a multiple of 4 (truncated)");
  }
  if (reinterpret_cast<std::uintptr_t>(data) % 4 != 0) {
    return Status(StatusCode::kInvalidArgument, "asset bytes must be 4-byte aligned");
  }
  if (Status s = ReadFormatVersion(data, size, out_version); !s.IsOk()) return s;
  const std::uint32_t version = *out_version;
  static_assert(kFormatVersion == 6, "the messages below name the version");
  if (version > kFormatVersion) {
    return Status(StatusCode::kNewerFormat,
                  "asset format is newer than this runtime reads (version 6); update the runtime");
  }
  if (version == 0) return Corrupt("format_version is 0 or missing");
  // Older formats are not read here (one layout to verify and look up); the baker still reads
  // them, so the message names the command that rewrites them.
  if (version < kFormatVersion) {
    return Status(StatusCode::kOlderFormat,
                  "asset format is older than this runtime reads (version 6); rewrite it with "
                  "`ctex-bake upgrade old.ctex -o new.ctex`");
  }
  return Status();
}

// Step 6: the FlatBuffers verifier over the whole buffer.
Status VerifyFlatBuffer(const std::uint8_t* data, std::size_t size) {
  flatbuffers::Verifier verifier(data, size);
  if (!fbs::VerifyAssetBuffer(verifier)) {
    return Status(StatusCode::kMalformed,
                  "malformed asset: FlatBuffers verification failed (truncated or damaged)");
  }
  return Status();
}

// Step 7, the semantic checks, from here to VerifyRows. Clips contiguous and covering every
// frame; each frame's fields.
Status VerifyClipsAndFrames(const fbs::Asset* root) {
  const auto* frames = root->frames();
  const auto* clips = root->clips();
  const auto* files = root->source_files();
  const std::size_t n = frames->size();
  if (n == 0) return Corrupt("frames: none");
  if (n > 65535) return Corrupt("frames: more than 65535 frames");
  if (clips->size() == 0) return Corrupt("clips: none");
  if (clips->size() > n) return Corrupt("clips: more clips than frames");
  std::size_t covered = 0;
  for (const fbs::Clip* clip : *clips) {
    if (clip->first_frame() != covered || clip->frame_count() == 0 ||
        clip->frame_count() > n - covered) {
      return Corrupt("clips: frames are not covered contiguously in clip order");
    }
    if (!Finite(clip->fps()) || clip->fps() <= 0.0f) return Corrupt("clips: fps is not positive");
    if (!Finite(clip->draw_scale()) || clip->draw_scale() <= 0.0f) {
      return Corrupt("clips: draw_scale is not positive");
    }
    covered += clip->frame_count();
  }
  if (covered != n) return Corrupt("clips: do not cover every frame");
  for (std::size_t i = 0; i < n; ++i) {
    const fbs::FrameRecord* f = frames->Get(flatbuffers::uoffset_t(i));
    if (f->clip() >= clips->size()) return Corrupt("frames: clip index out of range");
    const fbs::Clip* clip = clips->Get(f->clip());
    if (std::size_t(clip->first_frame()) + f->index_in_clip() != i) {
      return Corrupt("frames: clip or index_in_clip disagrees with the clip table");
    }
    if (f->source_file() >= files->size()) return Corrupt("frames: source_file out of range");
    // FrameRecord and SpriteRect hold canvas sides as int: bounded so that nothing built from
    // them (a trim offset plus a width) can overflow.
    if (f->source_width() > kMaxCanvasSide || f->source_height() > kMaxCanvasSide) {
      return Corrupt("frames: source_width or source_height above 1048576");
    }
    if (!BoxOnCanvas(f->bounds(), f->source_width(), f->source_height())) {
      return Corrupt("frames: bounds inverted or outside the source canvas");
    }
    if (!Finite(f->centroid()) || !Finite(f->velocity())) {
      return Corrupt("frames: centroid or velocity is not finite");
    }
    if (!Finite(f->pixel_volume()) || f->pixel_volume() < 0.0f) {
      return Corrupt("frames: pixel_volume is negative or not finite");
    }
  }
  return Status();
}

// One finite anchor per frame; their mean is ClipShift's reference R (= the frame-count-weighted
// mean of the clips' mean anchors).
Status VerifyAnchors(const fbs::Asset* root, std::size_t n, double* mean_x, double* mean_y) {
  const auto* anchors = root->anchors();
  if (!SizeIs(anchors, n)) return Corrupt("anchors: missing or not one per frame");
  double sum_x = 0.0, sum_y = 0.0;
  for (const fbs::Vec2* anchor : *anchors) {
    if (!Finite(*anchor)) return Corrupt("anchors: not finite");
    sum_x += anchor->x();
    sum_y += anchor->y();
  }
  *mean_x = sum_x / double(n);
  *mean_y = sum_y / double(n);
  return Status();
}

// Format 6: the made steps and their frames (the steps' edges: VerifyMadeEdges, on the view).
// Steps sorted by (from, to), each once, between two different drawn frames; their frames
// consecutive in step order, each naming its step, sharing the step's canvas and anchor, with
// finite measures; made frames need the atlas, as they have no source file.
Status VerifyMade(const fbs::Asset* root, std::size_t n, int* max_per_step) {
  constexpr std::uint32_t kMaxMadePerStep = 64;
  constexpr std::size_t kMaxMadeFrames = 1u << 22;
  const auto* steps = root->made_steps();
  const auto* made = root->made_frames();
  const std::size_t step_count = steps ? steps->size() : 0;
  const std::size_t made_count = made ? made->size() : 0;
  *max_per_step = 0;
  if (step_count == 0 && made_count == 0) return Status();
  if (step_count == 0 || made_count == 0) {
    return Corrupt("made_steps and made_frames: one is empty without the other");
  }
  if (made_count > kMaxMadeFrames) return Corrupt("made_frames: more than 4194304");
  if (root->atlas() == nullptr) return Corrupt("made_frames: present without an atlas");
  std::size_t next_made = 0;
  for (std::size_t i = 0; i < step_count; ++i) {
    const fbs::MadeStep* step = steps->Get(flatbuffers::uoffset_t(i));
    if (step->from() >= n || step->to() >= n || step->from() == step->to()) {
      return Corrupt("made_steps: from or to out of range, or equal");
    }
    if (i > 0) {
      const fbs::MadeStep* p = steps->Get(flatbuffers::uoffset_t(i - 1));
      if (std::make_pair(p->from(), p->to()) >= std::make_pair(step->from(), step->to())) {
        return Corrupt("made_steps: not sorted by (from, to), or a step given twice");
      }
    }
    if (step->made_count() < 1 || step->made_count() > kMaxMadePerStep) {
      return Corrupt("made_steps: made_count outside [1, 64]");
    }
    if (step->first_made() != next_made || step->made_count() > made_count - next_made) {
      return Corrupt("made_steps: frames are not consecutive in step order");
    }
    if (!Finite(step->exit_cost()) || step->exit_cost() < 0.0f) {
      return Corrupt("made_steps: exit_cost negative or not finite");
    }
    const fbs::MadeFrame* first = made->Get(step->first_made());
    for (std::uint32_t k = 0; k < step->made_count(); ++k) {
      const fbs::MadeFrame* m = made->Get(step->first_made() + k);
      if (m->step() != i) return Corrupt("made_frames: step disagrees with made_steps");
      if (m->source_width() < 1 || m->source_height() < 1 || m->source_width() > kMaxCanvasSide ||
          m->source_height() > kMaxCanvasSide) {
        return Corrupt("made_frames: canvas side outside [1, 1048576]");
      }
      if (m->source_width() != first->source_width() ||
          m->source_height() != first->source_height() || m->anchor().x() != first->anchor().x() ||
          m->anchor().y() != first->anchor().y()) {
        return Corrupt("made_frames: the frames of a step differ in canvas or anchor");
      }
      if (!BoxOnCanvas(m->bounds(), m->source_width(), m->source_height())) {
        return Corrupt("made_frames: bounds inverted or outside the canvas");
      }
      if (!Finite(m->anchor()) || !Finite(m->centroid())) {
        return Corrupt("made_frames: anchor or centroid is not finite");
      }
      if (!Finite(m->pixel_volume()) || m->pixel_volume() < 0.0f || !Finite(m->cost()) ||
          m->cost() < 0.0f) {
        return Corrupt("made_frames: pixel_volume or cost negative or not finite");
      }
    }
    next_made += step->made_count();
    *max_per_step = std::max(*max_per_step, int(step->made_count()));
  }
  if (next_made != made_count) return Corrupt("made_frames: not every frame is in a step");
  return Status();
}

// Format 5: atlas pages and sprites (absent together), authored events.
Status VerifyAtlasAndEvents(const fbs::Asset* root, std::size_t n) {
  const auto* frames = root->frames();
  // Format 5: atlas pages and one sprite per frame, absent together.
  const fbs::Atlas* atlas = root->atlas();
  const auto* sprites = root->sprites();
  if ((atlas == nullptr) != (sprites == nullptr)) {
    return Corrupt("atlas and sprites: one is present without the other");
  }
  if (atlas) {
    if (Status s = VerifyAtlas(atlas, sprites, frames, root->made_frames(), n); !s.IsOk()) {
      return s;
    }
  }
  // Format 5: authored events, names unique and non-empty, events sorted and in range.
  const auto* event_names = root->event_names();
  const auto* frame_events = root->frame_events();
  if (Status s = VerifyEvents(event_names, frame_events, n); !s.IsOk()) return s;
  return Status();
}

// The graph's CSR sizes and its per-edge values (the edges themselves: VerifyEdges).
Status VerifyGraphArrays(const fbs::Graph* graph, std::size_t n) {
  const auto* offsets = graph->offsets();
  const auto* neighbours = graph->neighbours();
  if (offsets->size() != n + 1) return Corrupt("graph.offsets: size is not N + 1");
  if (offsets->Get(0) != 0) return Corrupt("graph.offsets: first offset is not 0");
  for (std::size_t i = 0; i < n; ++i) {
    if (offsets->Get(flatbuffers::uoffset_t(i)) > offsets->Get(flatbuffers::uoffset_t(i + 1))) {
      return Corrupt("graph.offsets: not ascending");
    }
  }
  const std::size_t edges = offsets->Get(flatbuffers::uoffset_t(n));
  if (neighbours->size() != edges) return Corrupt("graph.neighbours: size is not offsets[N]");
  if (!SizeIs(graph->transition_cost(), edges)) {
    return Corrupt("graph.transition_cost: missing or not one per edge");
  }
  if (graph->embedding_weight() && graph->embedding_weight()->size() != edges) {
    return Corrupt("graph.embedding_weight: not one per edge");
  }
  if (graph->temporal() && graph->temporal()->size() != edges) {
    return Corrupt("graph.temporal: not one per edge");
  }
  if (!SizeIs(graph->continuity(), edges)) {
    return Corrupt("graph.continuity: missing or not one per edge");
  }
  if (!SizeIs(graph->path_cost(), edges)) {
    return Corrupt("graph.path_cost: missing or not one per edge");
  }
  for (std::size_t e = 0; e < edges; ++e) {
    const float continuity = graph->continuity()->Get(flatbuffers::uoffset_t(e));
    const float path_cost = graph->path_cost()->Get(flatbuffers::uoffset_t(e));
    // NaN (unknown) is allowed for continuity; a negative or infinite value is not.
    if (continuity < 0.0f || std::isinf(continuity)) {
      return Corrupt("graph.continuity: negative or infinite");
    }
    if (!Finite(path_cost) || path_cost < 0.0f) {
      return Corrupt("graph.path_cost: negative or not finite");
    }
  }
  return Status();
}

Status VerifyParams(const fbs::BakeParams* params) {
  if (!Finite(params->continuity_weight()) || params->continuity_weight() < 0.0f) {
    return Corrupt("params.continuity_weight: negative or not finite");
  }
  if (params->anchor() < fbs::Anchor::MIN || params->anchor() > fbs::Anchor::MAX) {
    return Corrupt("params.anchor: unknown anchor");
  }
  if (params->inbetweens() > 64) return Corrupt("params.inbetweens: above 64");
  return Status();
}

// The path tables' sizes (their rows: VerifyRows, once the view exists).
Status VerifyPathTables(const fbs::PathTables* paths, std::size_t n) {
  if (!SizeIs(paths->target_rank(), n)) return Corrupt("paths.target_rank: size is not N");
  if (!SizeIs(paths->row_starts(), n + 1)) return Corrupt("paths.row_starts: size is not N + 1");
  if (!paths->rows()) return Corrupt("paths.rows: missing");
  if (paths->max_path_frames() < 1 || paths->max_path_frames() > n) {
    return Corrupt("paths.max_path_frames: outside [1, N]");
  }
  return Status();
}

Status VerifyThresholds(const fbs::Thresholds* thresholds) {
  if (!Finite(thresholds->good()) || !Finite(thresholds->abrupt()) ||
      thresholds->good() > thresholds->abrupt()) {
    return Corrupt("thresholds: not finite, or good exceeds abrupt");
  }
  return Status();
}

// Not used by the runtime's paths, but its sizes must agree.
Status VerifyEmbedding(const fbs::Embedding* embedding, std::size_t n) {
  if (embedding->dimension() > embedding->stored_dims()) {
    return Corrupt("embedding: dimension exceeds stored_dims");
  }
  if (embedding->stored_dims() > 65535) return Corrupt("embedding: stored_dims above 65535");
  if (embedding->coordinates() && embedding->coordinates()->size() != 0 &&
      embedding->coordinates()->size() != n * embedding->stored_dims()) {
    return Corrupt("embedding.coordinates: size is not N x stored_dims");
  }
  return Status();
}

// Every edge needs its mirror (an edge only one way round would make EdgeIndex and
// TransitionCost disagree by direction). Each upward edge i -> j (i < j) is looked up in j's
// row, so the upward edges have that many distinct mirrors among the downward ones; when the
// two directions are equally many, every downward edge is one of those mirrors.
Status VerifyEdges(const Asset& view) {
  const std::size_t n = std::size_t(view.FrameCount());
  std::size_t upward = 0, downward = 0;
  for (int i = 0; i < int(n); ++i) {
    const auto row = view.Neighbours(i);
    const auto row_costs = view.NeighbourCosts(i);
    for (std::size_t e = 0; e < row.size(); ++e) {
      const std::uint32_t j = row[e];
      if (j >= n) return Corrupt("graph.neighbours: index out of range");
      if (int(j) == i) return Corrupt("graph.neighbours: a frame is its own neighbour");
      if (e > 0 && row[e - 1] >= j) return Corrupt("graph.neighbours: not strictly ascending");
      if (!Finite(row_costs[e]) || row_costs[e] < 0.0f) {
        return Corrupt("graph.transition_cost: negative or not finite");
      }
      if (std::uint32_t(i) > j) {
        ++downward;
        continue;
      }
      ++upward;
      // EdgeIndex only compares values, so j's row need not be checked yet.
      const int back = view.EdgeIndex(int(j), i);
      if (back < 0) return Corrupt("graph: an edge is not stored in both directions");
      if (view.NeighbourCosts(int(j))[std::size_t(back)] != row_costs[e]) {
        return Corrupt("graph.transition_cost: the two directions of an edge differ");
      }
    }
  }
  if (upward != downward) return Corrupt("graph: an edge is not stored in both directions");
  return Status();
}

// Every made step is a step a path can take: an edge of the graph (after VerifyEdges).
Status VerifyMadeEdges(const Asset& view) {
  for (int i = 0; i < view.MadeStepCount(); ++i) {
    const MadeStepRecord step = view.MadeStep(i);
    if (view.EdgeIndex(step.from, step.to) < 0) {
      return Corrupt("made_steps: a step is not an edge of the graph");
    }
  }
  return Status();
}

}  // namespace

Status Asset::Open(const void* data, std::size_t size, Verification verification) {
  return Open(std::span<const std::byte>(static_cast<const std::byte*>(data), data ? size : 0),
              verification);
}

// The steps in docs/FORMAT.md's order; the first failure is the status, nothing later runs.
Status Asset::Open(std::span<const std::byte> bytes, Verification verification) {
  Close();
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::size_t size = bytes.size();
  std::uint32_t version = 0;
  if (Status s = VerifyEnvelope(data, size, &version); !s.IsOk()) return s;
  if (Status s = VerifyFlatBuffer(data, size); !s.IsOk()) return s;
  const fbs::Asset* root = fbs::GetAsset(data);
  if (Status s = VerifyClipsAndFrames(root); !s.IsOk()) return s;
  const std::size_t n = root->frames()->size();
  double anchor_mean_x = 0.0, anchor_mean_y = 0.0;
  if (Status s = VerifyAnchors(root, n, &anchor_mean_x, &anchor_mean_y); !s.IsOk()) return s;
  int max_made_per_step = 0;
  if (Status s = VerifyMade(root, n, &max_made_per_step); !s.IsOk()) return s;
  if (Status s = VerifyAtlasAndEvents(root, n); !s.IsOk()) return s;
  if (Status s = VerifyGraphArrays(root->graph(), n); !s.IsOk()) return s;
  if (Status s = VerifyParams(root->params()); !s.IsOk()) return s;
  if (Status s = VerifyPathTables(root->paths(), n); !s.IsOk()) return s;
  if (Status s = VerifyThresholds(root->thresholds()); !s.IsOk()) return s;
  if (Status s = VerifyEmbedding(root->embedding(), n); !s.IsOk()) return s;

  // The view, then the checks that walk it.
  const auto* frames = root->frames();
  const auto* clips = root->clips();
  const auto* files = root->source_files();
  const auto* anchors = root->anchors();
  const fbs::Atlas* atlas = root->atlas();
  const auto* sprites = root->sprites();
  const auto* event_names = root->event_names();
  const auto* frame_events = root->frame_events();
  const fbs::Graph* graph = root->graph();
  const auto* offsets = graph->offsets();
  const auto* neighbours = graph->neighbours();
  const fbs::BakeParams* params = root->params();
  const fbs::PathTables* paths = root->paths();
  const fbs::Thresholds* thresholds = root->thresholds();
  const fbs::Embedding* embedding = root->embedding();
  Asset view;
  view.bytes_ = bytes.data();
  view.size_ = size;
  view.root_ = root;
  view.frames_ = frames->Data();
  view.offsets_ = offsets->data();
  view.neighbours_ = neighbours->data();
  view.costs_ = graph->transition_cost()->data();
  view.continuity_ = graph->continuity()->data();
  view.path_costs_ = graph->path_cost()->data();
  view.anchors_ = anchors->Data();
  if (atlas) {
    view.sprites_ = sprites->Data();
    view.atlas_info_.page_count = int(atlas->pages()->size());
    view.atlas_info_.padding = int(atlas->padding());
    view.atlas_info_.extrude = int(atlas->extrude());
    view.atlas_info_.premultiplied = atlas->premultiplied();
    view.atlas_info_.power_of_two = atlas->power_of_two();
    view.atlas_info_.max_page_size = int(atlas->max_page_size());
  }
  view.event_name_count_ = event_names ? int(event_names->size()) : 0;
  if (frame_events && frame_events->size() > 0) {
    view.frame_events_ = reinterpret_cast<const FrameEventRecord*>(frame_events->Data());
    view.frame_event_count_ = int(frame_events->size());
  }
  if (root->made_frames() && root->made_frames()->size() > 0) {
    view.made_steps_ = root->made_steps()->Data();
    view.made_frames_ = root->made_frames()->Data();
    view.made_step_count_ = int(root->made_steps()->size());
    view.made_frame_count_ = int(root->made_frames()->size());
    view.max_made_per_step_ = max_made_per_step;
  }
  view.continuity_weight_ = params->continuity_weight();
  view.anchor_mode_ = static_cast<AnchorMode>(params->anchor());
  view.anchor_mean_x_ = anchor_mean_x;
  view.anchor_mean_y_ = anchor_mean_y;
  view.target_rank_ = paths->target_rank()->data();
  view.edge_bits_ = paths->edge_bits();
  view.edge_mask_ = (1u << std::min<std::uint32_t>(view.edge_bits_, 16)) - 1u;
  view.step_slack_ = paths->step_slack();
  // rows_ stays null until the rows are checked: FirstMove may read them only then.
  view.row_starts_ = paths->row_starts()->data();
  view.first_move_bytes_ =
      n * sizeof(std::uint16_t) + (n + 1) * sizeof(std::uint32_t) + paths->rows()->size();
  view.coordinates_ = embedding->coordinates() && embedding->coordinates()->size() != 0
                          ? embedding->coordinates()->data()
                          : nullptr;
  view.frame_count_ = int(n);
  view.clip_count_ = int(clips->size());
  view.source_file_count_ = int(files->size());
  view.max_path_frames_ = int(paths->max_path_frames());
  view.embedding_dimension_ = int(embedding->dimension());
  view.stored_dimensions_ = int(embedding->stored_dims());
  view.format_version_ = version;
  view.thresholds_ = {thresholds->good(), thresholds->abrupt()};

  if (Status s = VerifyEdges(view); !s.IsOk()) return s;
  if (Status s = VerifyMadeEdges(view); !s.IsOk()) return s;
  if (Status s = VerifyRows(view, paths, &view.run_count_); !s.IsOk()) return s;
  view.rows_ = paths->rows()->data();
  // Step 8.
  if (verification == Verification::kFull) {
    if (Status s = VerifyFirstMoves(view); !s.IsOk()) return s;
  }
  *this = view;
  return Status();
}

}  // namespace ctex
