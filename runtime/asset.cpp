// SPDX-License-Identifier: MIT
// The verified asset's accessors, names and lookups (Asset::Open and its checks: asset_open.cpp).
#include "ctex/asset.h"

#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>

#include "allocate.h"
#include "ctex/ctex_generated.h"

namespace ctex {

namespace {

namespace fbs = ctex::schema;

const fbs::Asset* Root(const void* root) {
  return static_cast<const fbs::Asset*>(root);
}

}  // namespace

const char* AnchorModeName(AnchorMode mode) {
  switch (mode) {
    case AnchorMode::kGround:
      return "ground";
    case AnchorMode::kPivot:
      return "pivot";
    case AnchorMode::kCentroid:
      break;
  }
  return "centroid";
}

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid argument";
    case StatusCode::kBufferTooSmall:
      return "buffer too small";
    case StatusCode::kUnreachable:
      return "unreachable";
    case StatusCode::kNotAsset:
      return "not a ctex asset";
    case StatusCode::kNewerFormat:
      return "newer asset format";
    case StatusCode::kMalformed:
      return "malformed asset";
    case StatusCode::kCorrupt:
      return "corrupt asset";
    case StatusCode::kIoError:
      return "i/o error";
    case StatusCode::kOutOfMemory:
      return "out of memory";
    case StatusCode::kNotReady:
      return "not ready";
    case StatusCode::kOlderFormat:
      return "older asset format";
    case StatusCode::kNoAtlas:
      return "no atlas";
  }
  return "unknown status";
}

std::string_view Asset::Generator() const {
  if (!root_ || !Root(root_)->generator()) return {};
  return Root(root_)->generator()->string_view();
}

std::string_view Asset::ThresholdRule() const {
  if (!root_ || !Root(root_)->thresholds()->rule()) return {};
  return Root(root_)->thresholds()->rule()->string_view();
}

ClipRecord Asset::Clip(int clip) const {
  if (clip < 0 || clip >= clip_count_) return {};
  const fbs::Clip* c = Root(root_)->clips()->Get(flatbuffers::uoffset_t(clip));
  ClipRecord r;
  r.name = c->name()->string_view();
  if (c->origin()) r.origin = c->origin()->string_view();
  r.first_frame = int(c->first_frame());
  r.frame_count = int(c->frame_count());
  r.fps = c->fps();
  r.loops = c->loops();
  r.draw_scale = c->draw_scale();
  return r;
}

namespace {

const fbs::MadeStep& MadeStepAt(const void* steps, int index) {
  return static_cast<const fbs::MadeStep*>(steps)[index];
}

const fbs::MadeFrame& MadeFrameAt(const void* frames, int index) {
  return static_cast<const fbs::MadeFrame*>(frames)[index];
}

}  // namespace

MadeStepRecord Asset::MadeStep(int index) const {
  if (index < 0 || index >= made_step_count_) return {};
  const fbs::MadeStep& s = MadeStepAt(made_steps_, index);
  MadeStepRecord r;
  r.from = int(s.from());
  r.to = int(s.to());
  r.first_frame = frame_count_ + int(s.first_made());
  r.frame_count = int(s.made_count());
  r.exit_cost = s.exit_cost();
  return r;
}

int Asset::FindMadeStep(int from, int to) const {
  if (made_step_count_ == 0 || from < 0 || to < 0) return -1;
  const auto* begin = static_cast<const fbs::MadeStep*>(made_steps_);
  const auto* end = begin + made_step_count_;
  const auto key = std::make_pair(std::uint32_t(from), std::uint32_t(to));
  const auto* it = std::lower_bound(begin, end, key, [](const fbs::MadeStep& s, const auto& k) {
    return std::make_pair(s.from(), s.to()) < k;
  });
  return it != end && it->from() == key.first && it->to() == key.second ? int(it - begin) : -1;
}

int Asset::MadeStepOf(int frame) const {
  if (!IsMade(frame)) return -1;
  return int(MadeFrameAt(made_frames_, frame - frame_count_).step());
}

FrameRecord Asset::Frame(int frame) const {
  if (IsMade(frame)) {
    const fbs::MadeFrame& m = MadeFrameAt(made_frames_, frame - frame_count_);
    const fbs::MadeStep& step = MadeStepAt(made_steps_, int(m.step()));
    FrameRecord r;
    r.clip = int(static_cast<const fbs::FrameRecord*>(frames_)[step.from()].clip());
    r.index_in_clip = -1;
    r.source_file = -1;
    r.source_width = int(m.source_width());
    r.source_height = int(m.source_height());
    r.centroid = {m.centroid().x(), m.centroid().y()};
    r.pixel_volume = m.pixel_volume();
    r.bounds = {m.bounds().x0(), m.bounds().y0(), m.bounds().x1(), m.bounds().y1()};
    r.anchor = {m.anchor().x(), m.anchor().y()};
    r.made = true;
    return r;
  }
  if (frame < 0 || frame >= frame_count_) return {};
  const fbs::FrameRecord& f = static_cast<const fbs::FrameRecord*>(frames_)[frame];
  FrameRecord r;
  r.clip = int(f.clip());
  r.index_in_clip = int(f.index_in_clip());
  r.source_file = int(f.source_file());
  r.subimage = int(f.subimage());
  r.source_width = int(f.source_width());
  r.source_height = int(f.source_height());
  r.centroid = {f.centroid().x(), f.centroid().y()};
  r.velocity = {f.velocity().x(), f.velocity().y()};
  r.pixel_volume = f.pixel_volume();
  r.bounds = {f.bounds().x0(), f.bounds().y0(), f.bounds().x1(), f.bounds().y1()};
  const fbs::Vec2& anchor = static_cast<const fbs::Vec2*>(anchors_)[frame];
  r.anchor = {anchor.x(), anchor.y()};
  return r;
}

std::string_view Asset::SourceFile(int index) const {
  if (index < 0 || index >= source_file_count_) return {};
  return Root(root_)->source_files()->Get(flatbuffers::uoffset_t(index))->string_view();
}

int Asset::FindClip(std::string_view name) const {
  for (int c = 0; c < clip_count_; ++c) {
    if (Root(root_)->clips()->Get(flatbuffers::uoffset_t(c))->name()->string_view() == name) {
      return c;
    }
  }
  return -1;
}

namespace {

// A non-negative decimal integer that is the whole of `text` (at most 9 digits), or -1.
long ParseIndex(std::string_view text) {
  if (text.empty() || text.size() > 9) return -1;
  long value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return -1;
    value = value * 10 + (c - '0');
  }
  return value;
}

}  // namespace

int Asset::FindFrame(std::string_view name) const {
  if (!IsOpen()) return -1;
  const std::size_t colon = name.rfind(':');
  if (colon == std::string_view::npos) {
    const long index = ParseIndex(name);
    return index >= 0 && index < frame_count_ ? int(index) : -1;
  }
  const int clip = FindClip(name.substr(0, colon));
  if (clip < 0) return -1;
  const long index = ParseIndex(name.substr(colon + 1));
  const ClipRecord record = Clip(clip);
  return index >= 0 && index < record.frame_count ? record.first_frame + int(index) : -1;
}

AtlasPageRecord Asset::AtlasPage(int page) const {
  if (page < 0 || page >= atlas_info_.page_count) return {};
  const fbs::AtlasPage* p = Root(root_)->atlas()->pages()->Get(flatbuffers::uoffset_t(page));
  AtlasPageRecord r;
  r.name = p->name()->string_view();
  r.width = int(p->width());
  r.height = int(p->height());
  if (p->png() && p->png()->size() > 0) {
    r.png = {reinterpret_cast<const std::byte*>(p->png()->data()), p->png()->size()};
  }
  return r;
}

SpriteRect Asset::Sprite(int frame) const {
  if (!sprites_ || frame < 0 || frame >= ShownFrameCount()) return {};
  const fbs::Sprite& s = static_cast<const fbs::Sprite*>(sprites_)[frame];
  const fbs::AtlasPage* page = Root(root_)->atlas()->pages()->Get(s.page());
  SpriteRect r;
  glm::vec2 anchor{0.0f};
  if (frame < frame_count_) {
    const fbs::FrameRecord& f = static_cast<const fbs::FrameRecord*>(frames_)[frame];
    const fbs::Vec2& a = static_cast<const fbs::Vec2*>(anchors_)[frame];
    r.source_width = int(f.source_width());
    r.source_height = int(f.source_height());
    anchor = {a.x(), a.y()};
  } else {
    const fbs::MadeFrame& m = MadeFrameAt(made_frames_, frame - frame_count_);
    r.source_width = int(m.source_width());
    r.source_height = int(m.source_height());
    anchor = {m.anchor().x(), m.anchor().y()};
  }
  r.page = int(s.page());
  r.x = int(s.x());
  r.y = int(s.y());
  r.width = int(s.width());
  r.height = int(s.height());
  r.trim_x = s.trim_x();
  r.trim_y = s.trim_y();
  const float page_width = float(page->width()), page_height = float(page->height());
  r.uv0 = {float(r.x) / page_width, float(r.y) / page_height};
  r.uv1 = {float(r.x + r.width) / page_width, float(r.y + r.height) / page_height};
  r.origin = {anchor.x - float(r.trim_x), anchor.y - float(r.trim_y)};
  return r;
}

std::string_view Asset::EventName(int index) const {
  if (index < 0 || index >= event_name_count_) return {};
  return Root(root_)->event_names()->Get(flatbuffers::uoffset_t(index))->string_view();
}

int Asset::FindEvent(std::string_view name) const {
  for (int i = 0; i < event_name_count_; ++i) {
    if (EventName(i) == name) return i;
  }
  return -1;
}

std::span<const FrameEventRecord> Asset::FrameEvents(int frame) const {
  if (frame < 0 || frame >= frame_count_ || frame_event_count_ == 0) return {};
  const FrameEventRecord* begin = frame_events_;
  const FrameEventRecord* end = frame_events_ + frame_event_count_;
  const auto by_frame = [](const FrameEventRecord& e, std::uint32_t f) { return e.frame < f; };
  const FrameEventRecord* first = std::lower_bound(begin, end, std::uint32_t(frame), by_frame);
  const FrameEventRecord* last = first;
  while (last != end && last->frame == std::uint32_t(frame)) ++last;
  return {first, std::size_t(last - first)};
}

int Asset::EdgeIndex(int from, int to) const {
  if (from < 0 || from >= frame_count_ || to < 0) return -1;
  const std::uint32_t* begin = neighbours_ + offsets_[from];
  const std::uint32_t* end = neighbours_ + offsets_[from + 1];
  const std::uint32_t* it = std::lower_bound(begin, end, std::uint32_t(to));
  return it != end && *it == std::uint32_t(to) ? int(it - begin) : -1;
}

float Asset::MadeStepCost(int from, int to) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  if (IsMade(to)) {
    const fbs::MadeFrame& m = MadeFrameAt(made_frames_, to - frame_count_);
    const fbs::MadeStep& step = MadeStepAt(made_steps_, int(m.step()));
    const int first = frame_count_ + int(step.first_made());
    const bool follows = to == first ? from == int(step.from()) : from == to - 1;
    return follows ? m.cost() : kNaN;
  }
  if (IsMade(from)) {
    const fbs::MadeStep& step = MadeStepAt(made_steps_, MadeStepOf(from));
    const int last = frame_count_ + int(step.first_made() + step.made_count()) - 1;
    return from == last && to == int(step.to()) ? step.exit_cost() : kNaN;
  }
  return kNaN;
}

float Asset::TransitionCost(int from, int to) const {
  if (made_frame_count_ > 0 && (IsMade(from) || IsMade(to))) return MadeStepCost(from, to);
  const int e = EdgeIndex(from, to);
  return e < 0 ? std::numeric_limits<float>::quiet_NaN() : costs_[offsets_[from] + unsigned(e)];
}

glm::vec2 Asset::ClipShift(int clip) const {
  if (clip_count_ <= 1 || clip < 0 || clip >= clip_count_) return glm::vec2(0.0f);
  const fbs::Clip* c = Root(root_)->clips()->Get(flatbuffers::uoffset_t(clip));
  const std::uint32_t first = c->first_frame(), count = c->frame_count();
  if (count == 0) return glm::vec2(0.0f);
  const auto* anchors = static_cast<const fbs::Vec2*>(anchors_);
  double sx = 0.0, sy = 0.0;
  for (std::uint32_t i = first; i < first + count; ++i) {
    sx += anchors[i].x();
    sy += anchors[i].y();
  }
  return {float(anchor_mean_x_ - sx / double(count)), float(anchor_mean_y_ - sy / double(count))};
}

int Asset::NextFrame(int frame) const {
  if (IsMade(frame)) {
    const fbs::MadeStep& step = MadeStepAt(made_steps_, MadeStepOf(frame));
    const int last = frame_count_ + int(step.first_made() + step.made_count()) - 1;
    return frame < last ? frame + 1 : -1;
  }
  if (frame < 0 || frame >= frame_count_) return -1;
  const fbs::FrameRecord& f = static_cast<const fbs::FrameRecord*>(frames_)[frame];
  const fbs::Clip* clip = Root(root_)->clips()->Get(f.clip());
  if (f.index_in_clip() + 1 < clip->frame_count()) return frame + 1;
  return clip->loops() && clip->frame_count() > 1 ? int(clip->first_frame()) : -1;
}

float Asset::ContinuityCost(int from, int to) const {
  if (made_frame_count_ > 0 && (IsMade(from) || IsMade(to))) return MadeStepCost(from, to);
  const int e = EdgeIndex(from, to);
  if (e >= 0) return continuity_[offsets_[from] + unsigned(e)];
  return to >= 0 && to == NextFrame(from) ? 0.0f : std::numeric_limits<float>::quiet_NaN();
}

}  // namespace ctex
