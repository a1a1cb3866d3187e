// SPDX-License-Identifier: MIT
#include "viewer.h"

#include <GL/gl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ctex/bake/error.h"

namespace ctex::viewer {
namespace {

using bake::plot::Colour;

ImU32 Col(Colour c, float alpha = 1.0f) {
  return IM_COL32(c.r, c.g, c.b, int(std::lround(c.a * std::clamp(alpha, 0.0f, 1.0f))));
}

std::string FrameName(const bake::AssetContents& a, int frame) {
  if (frame < 0 || frame >= int(a.frames.size())) return "-";
  return bake::FrameName(a, frame);
}

std::string CostText(float cost) {
  if (!std::isfinite(cost)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, cost >= 10 ? "%.1f" : "%.3f", cost);
  return buffer;
}

constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                    ImGuiWindowFlags_NoCollapse |
                                    ImGuiWindowFlags_NoBringToFrontOnFocus;

}  // namespace

Viewer::Viewer(const std::string& asset_path, const std::string& frames_root,
               const std::vector<int>& keyframes) {
  asset_ = bake::OpenAsset(asset_path);
  sources_ = std::make_unique<bake::SourceFrames>(&asset_->contents, asset_path, frames_root);
  textures_.assign(asset_->contents.frames.size(), 0u);
  page_textures_.assign(std::size_t(asset_->view().Atlas().page_count), 0u);
  options_.arrival = ArrivalMode::kLoopClip;
  const Status status = player_.Init(asset_->view(), options_);
  if (!status.IsOk()) throw bake::Error(asset_path + ": player: " + status.Message());
  player_.Play(keyframes.empty() ? 0 : keyframes[0]);
  for (std::size_t i = 1; i < keyframes.size(); ++i) Target(keyframes[i], true);
  // Load the first frame now (its atlas page, or its source) so a missing file fails before the
  // window opens.
  sources_->Load(keyframes.empty() ? 0 : keyframes[0]);
}

Viewer::~Viewer() {
  for (unsigned t : textures_) {
    if (t) glDeleteTextures(1, &t);
  }
  for (unsigned t : page_textures_) {
    if (t) glDeleteTextures(1, &t);
  }
}

namespace {

GLuint UploadTexture(const bake::RgbaImage& image) {
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               image.pixels.data());
  return texture;
}

}  // namespace

unsigned Viewer::PageTexture(int page) {
  if (page_textures_[std::size_t(page)]) return page_textures_[std::size_t(page)];
  const bake::RgbaImage& stored = sources_->Page(page);
  GLuint texture = 0;
  if (asset_->view().Atlas().premultiplied) {
    // ImGui blends straight alpha (src alpha, 1 - src alpha): undo the premultiplication, as an
    // engine that blends so would (one that blends premultiplied uses the page as it is).
    bake::RgbaImage straight = stored;
    for (std::size_t i = 0; i < straight.pixels.size(); i += 4) {
      const int a = straight.pixels[i + 3];
      for (int c = 0; c < 3; ++c) {
        std::uint8_t& v = straight.pixels[i + std::size_t(c)];
        v = a ? std::uint8_t(std::min(255L, std::lround(v * 255.0 / a))) : 0;
      }
    }
    texture = UploadTexture(straight);
  } else {
    texture = UploadTexture(stored);
  }
  page_textures_[std::size_t(page)] = texture;
  return texture;
}

void Viewer::DrawSprite(ImDrawList* draw, int frame, glm::vec2 position, float scale,
                        glm::vec2 anchor, glm::vec2 screen_offset, float screen_scale,
                        unsigned tint) {
  auto screen = [&](glm::vec2 p) {
    const glm::vec2 q = screen_offset + screen_scale * p;
    return ImVec2(q.x, q.y);
  };
  const SpriteRect sprite = asset_->view().Sprite(frame);
  if (sprite.page >= 0) {
    // The runtime's formula (asset.h): top-left = position - scale * origin, size = scale *
    // (width, height), texture from uv0 to uv1 of the page.
    const glm::vec2 top_left = position - scale * sprite.origin;
    const glm::vec2 size = scale * glm::vec2(float(sprite.width), float(sprite.height));
    draw->AddImage(ImTextureID(std::intptr_t(PageTexture(sprite.page))), screen(top_left),
                   screen(top_left + size), ImVec2(sprite.uv0.x, sprite.uv0.y),
                   ImVec2(sprite.uv1.x, sprite.uv1.y), tint);
    return;
  }
  const bake::FrameInfo& f = contents().frames[std::size_t(frame)];
  const glm::vec2 canvas(float(f.source_width), float(f.source_height));
  draw->AddImage(ImTextureID(std::intptr_t(Texture(frame))), screen(position - scale * anchor),
                 screen(position + scale * (canvas - anchor)), ImVec2(0, 0), ImVec2(1, 1), tint);
}

unsigned Viewer::Texture(int frame) {
  if (textures_[frame]) return textures_[frame];
  textures_[frame] = UploadTexture(sources_->Load(frame));
  return textures_[frame];
}

void Viewer::Target(int frame, bool queue) {
  std::uint32_t request = 0;
  const Status status = queue ? player_.Queue(frame, &request) : player_.GoTo(frame, &request);
  if (!status.IsOk()) {
    log_.push_front("GoTo " + FrameName(contents(), frame) + ": " + status.Message());
    return;
  }
  if (!queue) pending_.clear();
  pending_.push_back(frame);
  const std::span<const SequenceFrame> plan = player_.Plan();
  last_plan_.assign(plan.begin(), plan.end());
}

void Viewer::Restart() {
  const int frame = player_.State().frame;
  const std::vector<int> targets = pending_;
  pending_.clear();
  options_.speed = speed_;
  options_.root_motion = extract_ ? RootMotion::kExtract : RootMotion::kInPlace;
  options_.arrival = ArrivalMode(arrival_);
  const Status status = player_.Init(asset_->view(), options_);
  if (!status.IsOk()) {
    log_.push_front(std::string("player: ") + status.Message());
    return;
  }
  player_.Play(std::max(frame, 0));
  for (int t : targets) Target(t, true);
}

void Viewer::Tick(float seconds) {
  SpriteState state;
  player_.Update(seconds, &state);
  object_ += state.root_delta;
  PlayerEvent events[64];
  for (int n; (n = player_.PollEvents(events)) > 0;) {
    for (int i = 0; i < n; ++i) {
      const PlayerEvent& e = events[i];
      if (e.type == PlayerEventType::kTransition) {
        ++transitions_;
        log_.push_front("jump " + FrameName(contents(), e.previous_frame) + " -> " +
                        FrameName(contents(), e.frame) + "  cost " + CostText(e.cost) + " " +
                        TransitionQualityName(e.quality));
      } else if (e.type == PlayerEventType::kAbruptTransition) {
        ++abrupt_;
      } else if (e.type == PlayerEventType::kFrameEvent) {
        log_.push_front("event " + std::string(e.event_name) + " at " +
                        FrameName(contents(), e.frame));
      } else if (e.type == PlayerEventType::kArrived) {
        log_.push_front("arrived at " + FrameName(contents(), e.target));
        const auto it = std::find(pending_.begin(), pending_.end(), e.target);
        if (it != pending_.end()) pending_.erase(pending_.begin(), it + 1);
      }
    }
  }
  while (log_.size() > 8) log_.pop_back();
}

void Viewer::Draw(float width, float height) {
  layout_ = Layout();
  const float top = std::floor(height * 0.66f);
  const float stage_w = std::floor(width * 0.40f), scatter_w = std::floor(width * 0.36f);
  DrawStage({0, 0, stage_w, top});
  DrawScatter({stage_w, 0, scatter_w, top});
  DrawControls({stage_w + scatter_w, 0, width - stage_w - scatter_w, top});
  DrawFilmstrip({0, top, width, height - top});
}

void Viewer::DrawStage(Box box) {
  ImGui::SetNextWindowPos({box.x, box.y});
  ImGui::SetNextWindowSize({box.w, box.h});
  ImGui::Begin("Stage", nullptr, kPanel);
  const SpriteState& s = player_.State();
  const bake::AssetContents& a = contents();
  ImGui::Text("%s  (#%d)   offset %.1f, %.1f   scale %.3f   %s", FrameName(a, s.frame).c_str(),
              s.frame, s.offset.x, s.offset.y, s.scale, s.travelling ? "travelling" : "");
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const Box canvas{origin.x, origin.y, avail.x, avail.y};
  layout_.stage = canvas;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  if (s.frame >= 0) {
    const bake::FrameInfo& f = a.frames[s.frame];
    Colour bg = sources_->Background(s.frame);
    if (bg.a == 0) bg = {235, 235, 235, 255};
    layout_.stage_background = bg;
    draw->AddRectFilled(origin, {origin.x + avail.x, origin.y + avail.y}, Col(bg));
    // One zoom and one camera for the whole session, as a game's: the stage never pans or zooms
    // to chase the sprite, so a sprite that drifts would be seen leaving it. The camera follows
    // only the game object (root motion), and starts with the first frame's anchor at the
    // stage's centre, the largest canvas (drawn size) fitting it twice over.
    if (!camera_set_) {
      float largest_w = 1, largest_h = 1;
      for (const bake::FrameInfo& frame : a.frames) {
        const float draw_scale = a.clips[std::size_t(frame.clip)].draw_scale;
        largest_w = std::max(largest_w, frame.source_width * draw_scale);
        largest_h = std::max(largest_h, frame.source_height * draw_scale);
      }
      view_scale_ = 0.5f * std::min(avail.x / largest_w, avail.y / largest_h);
      const glm::vec2 view{avail.x / view_scale_, avail.y / view_scale_};
      camera_ = s.position - view * 0.5f;
      camera_set_ = true;
    }
    auto to_screen = [&](glm::vec2 p) {
      return ImVec2(origin.x + (p.x - object_.x - camera_.x) * view_scale_,
                    origin.y + (p.y - object_.y - camera_.y) * view_scale_);
    };
    // Source pixel x lands at position + scale * (x - anchor), relative to the game object
    // (player.h; position carries the clip's alignment and the decaying offset).
    const glm::vec2 anchor = f.anchor;
    auto place = [&](glm::vec2 x) { return object_ + s.position + s.scale * (x - anchor); };
    // to_screen as an affine map, for DrawSprite.
    const glm::vec2 screen_offset =
        glm::vec2(origin.x, origin.y) - (object_ + camera_) * view_scale_;
    draw->PushClipRect(origin, {origin.x + avail.x, origin.y + avail.y}, true);
    DrawSprite(draw, s.frame, object_ + s.position, s.scale, anchor, screen_offset, view_scale_,
               IM_COL32(255, 255, 255, 255));
    // The crossfade hint, as an engine with alpha only draws it (player.h): the from-frame over
    // the frame with alpha blend_weight.
    if (s.blend_weight > 0.0f && s.blend_from_frame >= 0) {
      DrawSprite(draw, s.blend_from_frame, object_ + s.blend_from_position, s.blend_from_scale,
                 s.blend_from_anchor, screen_offset, view_scale_,
                 IM_COL32(255, 255, 255, int(std::lround(255 * s.blend_weight))));
      layout_.crossfade = s.blend_weight;
    }
    draw->PopClipRect();
    const ImVec2 centroid = to_screen(place(f.centroid));
    const ImVec2 b0 = to_screen(place(glm::vec2(float(f.bounds.x0), float(f.bounds.y0))));
    const ImVec2 b1 = to_screen(place(glm::vec2(float(f.bounds.x1), float(f.bounds.y1))));
    layout_.frame = s.frame;
    layout_.sprite_centroid = {centroid.x, centroid.y};
    layout_.sprite = {b0.x, b0.y, b1.x - b0.x, b1.y - b0.y};
  }
  ImGui::End();
}

void Viewer::DrawScatter(Box box) {
  ImGui::SetNextWindowPos({box.x, box.y});
  ImGui::SetNextWindowSize({box.w, box.h});
  ImGui::Begin("Embedding", nullptr, kPanel);
  const bake::AssetContents& a = contents();
  ImGui::TextUnformatted("first two dimensions; click a frame to go there");
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  layout_.scatter = {origin.x, origin.y, avail.x, avail.y};
  ImGui::InvisibleButton("scatter", avail);
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, {origin.x + avail.x, origin.y + avail.y},
                      IM_COL32(255, 255, 255, 255));
  const int n = int(a.frames.size()), dims = a.stored_dims;
  auto coord = [&](int i, int k) {
    return k < dims ? a.coordinates[std::size_t(i) * dims + k] : 0.0f;
  };
  float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k)
      lo[k] = std::min(lo[k], coord(i, k)), hi[k] = std::max(hi[k], coord(i, k));
  }
  const float unit = std::max(std::max(hi[0] - lo[0], 1e-6f) * 1.1f / avail.x,
                              std::max(hi[1] - lo[1], 1e-6f) * 1.1f / avail.y);
  const float cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
  auto at = [&](int i) {
    return ImVec2(origin.x + avail.x / 2 + (coord(i, 0) - cx) / unit,
                  origin.y + avail.y / 2 - (coord(i, 1) - cy) / unit);
  };
  draw->PushClipRect(origin, {origin.x + avail.x, origin.y + avail.y}, true);
  for (int u = 0; u < n; ++u) {
    for (std::uint32_t e = a.offsets[u]; e < a.offsets[u + 1]; ++e) {
      const int v = int(a.neighbours[e]);
      if (v <= u) continue;
      draw->AddLine(at(u), at(v),
                    a.temporal[e] ? Col(bake::plot::CategoryColour(a.frames[u].clip), 0.3f)
                                  : IM_COL32(120, 120, 120, 40));
    }
  }
  for (int i = 0; i < n; ++i) {
    draw->AddCircleFilled(at(i), 3.0f, Col(bake::plot::CategoryColour(a.frames[i].clip)), 10);
  }
  // The rest of the planned path, from the frame on screen.
  const std::span<const SequenceFrame> plan = player_.Plan();
  if (plan.size() > std::size_t(player_.PlanPosition()) + 1) {
    std::vector<ImVec2> points;
    for (std::size_t i = std::size_t(player_.PlanPosition()); i < plan.size(); ++i) {
      points.push_back(at(plan[i].frame));
    }
    draw->AddPolyline(points.data(), int(points.size()), IM_COL32(0, 0, 0, 255), 0, 2.5f);
    draw->AddCircle(points.back(), 7.0f, IM_COL32(0, 0, 0, 255), 16, 2.0f);
    layout_.plan_drawn = true;
  }
  const int frame = player_.State().frame;
  if (frame >= 0) draw->AddCircle(at(frame), 8.0f, IM_COL32(220, 0, 0, 255), 16, 2.5f);
  // Legend.
  float ly = origin.y + 6;
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    draw->AddCircleFilled({origin.x + 12, ly + 7}, 4.0f, Col(bake::plot::CategoryColour(int(c))));
    draw->AddText({origin.x + 22, ly}, IM_COL32(40, 40, 40, 255), a.clips[c].name.c_str());
    ly += 16;
  }
  draw->PopClipRect();
  if (hovered || clicked) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    int best = -1;
    float best_d = 10.0f * 10.0f;
    for (int i = 0; i < n; ++i) {
      const ImVec2 p = at(i);
      const float d = (p.x - mouse.x) * (p.x - mouse.x) + (p.y - mouse.y) * (p.y - mouse.y);
      if (d < best_d) best = i, best_d = d;
    }
    if (best >= 0) {
      ImGui::SetTooltip("%s (#%d)", FrameName(a, best).c_str(), best);
      if (clicked) Target(best, false);
    }
  }
  ImGui::End();
}

void Viewer::DrawControls(Box box) {
  ImGui::SetNextWindowPos({box.x, box.y});
  ImGui::SetNextWindowSize({box.w, box.h});
  ImGui::Begin("Player", nullptr, kPanel);
  const bake::AssetContents& a = contents();
  bool changed = false;
  ImGui::TextUnformatted("Resequencing (paper 3.5.1)");
  changed |= ImGui::Checkbox("fill skipped frames", &options_.resequence.fill_skipped);
  changed |= ImGui::Checkbox("match centroid velocity", &options_.resequence.match_velocity);
  changed |= ImGui::Checkbox("correct scale", &options_.resequence.correct_scale);
  if (ImGui::SliderFloat("speed", &speed_, 0.0f, 3.0f, "%.2f")) player_.SetSpeed(speed_);
  if (ImGui::Checkbox("extract root motion", &extract_)) {
    player_.SetRootMotion(extract_ ? RootMotion::kExtract : RootMotion::kInPlace);
  }
  const char* arrivals[] = {"hold", "loop clip", "play on"};
  if (ImGui::Combo("on arrival", &arrival_, arrivals, 3))
    player_.SetArrivalMode(ArrivalMode(arrival_));
  if (changed) Restart();
  ImGui::Separator();
  ImGui::Text("%d jumps, %d abrupt; %d targets pending", transitions_, abrupt_,
              player_.PendingTargetCount());
  ImGui::Text("good < %.3f, abrupt > %.3f", a.good_threshold, a.abrupt_threshold);
  ImGui::Separator();
  // The residual-variance curves, ST-Isomap and plain Isomap, with the chosen dimension.
  ImGui::Text("residual variance (d = %d)", a.dimension);
  const ImVec2 o = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x, h = 130;
  ImGui::Dummy({w, h});
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(o, {o.x + w, o.y + h}, IM_COL32(255, 255, 255, 255));
  float top = 0.05f;
  for (float v : a.residual_variance) top = std::max(top, v);
  for (float v : a.residual_variance_isomap) top = std::max(top, v);
  auto point = [&](std::size_t i, float v, std::size_t count) {
    return ImVec2(o.x + 12 + (w - 24) * float(i) / float(std::max<std::size_t>(count - 1, 1)),
                  o.y + h - 12 - (h - 24) * v / top);
  };
  const std::vector<float>* curves[2] = {&a.residual_variance_isomap, &a.residual_variance};
  for (int c = 0; c < 2; ++c) {
    const auto& values = *curves[c];
    for (std::size_t i = 0; i < values.size(); ++i) {
      const ImVec2 p = point(i, values[i], values.size());
      if (i)
        draw->AddLine(point(i - 1, values[i - 1], values.size()), p,
                      Col(bake::plot::CategoryColour(c)), 2.0f);
      draw->AddCircleFilled(p, 3.0f, Col(bake::plot::CategoryColour(c)));
    }
  }
  if (a.dimension >= 1 && a.dimension <= int(a.residual_variance.size())) {
    draw->AddCircle(
        point(a.dimension - 1, a.residual_variance[a.dimension - 1], a.residual_variance.size()),
        7.0f, IM_COL32(0, 0, 0, 255), 16, 2.0f);
  }
  ImGui::TextColored(ImVec4(0.12f, 0.47f, 0.71f, 1), "Isomap");
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.05f, 1), "ST-Isomap");
  ImGui::SameLine();
  ImGui::TextUnformatted("(dimension 1..10)");
  ImGui::Separator();
  for (const std::string& line : log_) ImGui::TextUnformatted(line.c_str());
  ImGui::End();
}

void Viewer::DrawFilmstrip(Box box) {
  ImGui::SetNextWindowPos({box.x, box.y});
  ImGui::SetNextWindowSize({box.w, box.h});
  ImGui::Begin("Planned path", nullptr, kPanel | ImGuiWindowFlags_HorizontalScrollbar);
  const bake::AssetContents& a = contents();
  const std::vector<SequenceFrame>& plan = last_plan_;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  layout_.filmstrip = {origin.x, origin.y, avail.x, avail.y};
  if (plan.empty()) {
    ImGui::TextUnformatted("no path yet: click a frame in the embedding, or --goto A,B,...");
    ImGui::End();
    return;
  }
  // The frame on screen: the plan position while travelling, the end once arrived.
  const bool travelling = !player_.Plan().empty();
  const std::size_t current =
      travelling ? std::min<std::size_t>(std::size_t(player_.PlanPosition()), plan.size() - 1)
                 : plan.size() - 1;
  ImGui::Text(
      "%zu frames planned, on frame %zu; band = the step into the frame (good / inspect "
      "/ abrupt) and its cost; * = filled in; red = on screen",
      plan.size(), current + 1);
  const ImVec2 start = ImGui::GetCursorScreenPos();
  const float cell = 92, thumb = 88, band = 18, gap = 6;
  // One crop for every thumbnail: the union of the planned frames' boxes.
  float bx0 = 1e30f, by0 = 1e30f, bx1 = -1e30f, by1 = -1e30f;
  for (const SequenceFrame& f : plan) {
    const bake::FrameInfo& info = a.frames[f.frame];
    bx0 = std::min(bx0, float(info.bounds.x0)), by0 = std::min(by0, float(info.bounds.y0));
    bx1 = std::max(bx1, float(info.bounds.x1)), by1 = std::max(by1, float(info.bounds.y1));
  }
  const float side = std::max(bx1 - bx0, by1 - by0) * 1.1f + 4;
  const float ccx = (bx0 + bx1) / 2, ccy = (by0 + by1) / 2;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const std::size_t first = current > 2 ? current - 2 : 0;
  for (std::size_t i = first; i < plan.size(); ++i) {
    const SequenceFrame& f = plan[i];
    const bake::FrameInfo& info = a.frames[f.frame];
    const ImVec2 p{start.x + float(i - first) * (cell + gap), start.y};
    const Colour colour = i == 0 ? Colour{150, 150, 150} : bake::QualityColour(f.quality);
    draw->AddRectFilled(p, {p.x + cell, p.y + band}, Col(colour));
    const std::string text = i == 0 ? std::string("on screen") : CostText(f.cost);
    draw->AddText({p.x + 4, p.y + 2}, IM_COL32(255, 255, 255, 255), text.c_str());
    Colour bg = sources_->Background(f.frame);
    if (bg.a == 0) bg = {235, 235, 235, 255};
    const ImVec2 t0{p.x + (cell - thumb) / 2, p.y + band + 2};
    const ImVec2 t1{t0.x + thumb, t0.y + thumb};
    draw->AddRectFilled(t0, t1, Col(bg));
    // The frame at scale 1 with its anchor at the anchor (source pixels as drawn), the crop
    // square [ccx - side / 2, ccy - side / 2] + side mapped onto the thumbnail.
    const float k = thumb / side;
    draw->PushClipRect(t0, t1, true);
    DrawSprite(draw, f.frame, info.anchor, 1.0f, info.anchor,
               glm::vec2(t0.x - (ccx - side / 2) * k, t0.y - (ccy - side / 2) * k), k,
               IM_COL32(255, 255, 255, 255));
    draw->PopClipRect();
    if (i == current)
      draw->AddRect({t0.x - 2, t0.y - 2}, {t1.x + 2, t1.y + 2}, IM_COL32(220, 0, 0, 255), 0, 0,
                    3.0f);
    const std::string name = FrameName(a, f.frame) + (f.filled ? "*" : "");
    draw->AddText({p.x + 2, t1.y + 3}, IM_COL32(40, 40, 40, 255), name.c_str());
    if (p.x + cell <= origin.x + avail.x) {
      layout_.cells.push_back({{p.x, p.y, cell, band}, colour});
    }
  }
  ImGui::Dummy({float(plan.size() - first) * (cell + gap), band + thumb + 24});
  ImGui::End();
}

std::string Viewer::LayoutText() const {
  std::ostringstream out;
  const Layout& l = layout_;
  auto box = [&](const char* name, const Box& b) {
    out << name << ' ' << b.x << ' ' << b.y << ' ' << b.w << ' ' << b.h << '\n';
  };
  out << "frame " << l.frame << '\n';
  out << "sprite_centroid " << l.sprite_centroid.x << ' ' << l.sprite_centroid.y << '\n';
  box("sprite", l.sprite);
  out << "crossfade " << l.crossfade << '\n';
  box("stage", l.stage);
  out << "stage_background " << int(l.stage_background.r) << ' ' << int(l.stage_background.g) << ' '
      << int(l.stage_background.b) << '\n';
  box("scatter", l.scatter);
  box("filmstrip", l.filmstrip);
  out << "clips " << contents().clips.size() << '\n';
  out << "plan_drawn " << (l.plan_drawn ? 1 : 0) << '\n';
  for (const auto& c : l.cells) {
    out << "cell " << c.band.x << ' ' << c.band.y << ' ' << c.band.w << ' ' << c.band.h << ' '
        << int(c.colour.r) << ' ' << int(c.colour.g) << ' ' << int(c.colour.b) << '\n';
  }
  return out.str();
}

}  // namespace ctex::viewer
