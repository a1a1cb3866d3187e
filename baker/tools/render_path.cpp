// SPDX-License-Identifier: MIT
// render-path: the re-sequenced animation drawn as a game draws it, and our animated-GIF
// encoder (render_path.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <unordered_map>

#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/tools/render_path.h"

namespace ctex::bake {

namespace {

// The canvas box that a state places the frame's coverage box in: source pixel x lands at
// position + scale * (x - anchor) (SpriteState).
void PlacedBox(const FrameInfo& f, glm::vec2 anchor, glm::vec2 position, float scale,
               double box[4]) {
  box[0] = position.x + scale * (f.bounds.x0 - anchor.x);
  box[1] = position.y + scale * (f.bounds.y0 - anchor.y);
  box[2] = position.x + scale * (f.bounds.x1 - anchor.x);
  box[3] = position.y + scale * (f.bounds.y1 - anchor.y);
}

// Adds `weight` x the frame `src` placed by (anchor, position, scale) to the premultiplied RGBA
// layer `acc` (width x height, canvas origin ox, oy): a bilinear premultiplied sample per canvas
// pixel centre.
void AddPlaced(const RgbaImage& src, const FrameInfo& f, glm::vec2 anchor, glm::vec2 position,
               float scale, float weight, int ox, int oy, int width, int height,
               std::vector<float>& acc) {
  double box[4];
  PlacedBox(f, anchor, position, scale, box);
  const int px0 = std::max(0, int(std::floor(box[0] - scale)) - ox);
  const int px1 = std::min(width, int(std::ceil(box[2] + scale)) - ox);
  const int py0 = std::max(0, int(std::floor(box[1] - scale)) - oy);
  const int py1 = std::min(height, int(std::ceil(box[3] + scale)) - oy);
  for (int y = py0; y < py1; ++y) {
    for (int x = px0; x < px1; ++x) {
      // The source point this canvas pixel centre shows.
      const double sx = anchor.x + (x + ox + 0.5 - position.x) / scale - 0.5;
      const double sy = anchor.y + (y + oy + 0.5 - position.y) / scale - 0.5;
      const int ix = int(std::floor(sx)), iy = int(std::floor(sy));
      const double fx = sx - ix, fy = sy - iy;
      double sample[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          const int qx = ix + dx, qy = iy + dy;
          if (qx < 0 || qy < 0 || qx >= src.width || qy >= src.height) continue;
          const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
          const std::uint8_t* p = src.At(qx, qy);
          const double a = p[3] / 255.0;
          for (int c = 0; c < 3; ++c) sample[c] += w * a * p[c];
          sample[3] += w * a;
        }
      }
      float* d = &acc[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
      for (int c = 0; c < 4; ++c) d[c] += float(weight * sample[c]);
    }
  }
}

}  // namespace

std::vector<SpriteState> PlayPath(const ctex::Asset& asset, const std::vector<int>& keyframes,
                                  const PlayerOptions& options, float fps, int hold_ticks,
                                  int max_ticks) {
  if (keyframes.empty()) throw Error("play: no keyframes");
  if (!(fps > 0.0f) || !std::isfinite(fps)) throw Error("play: fps must be positive");
  Player player;
  PlayerOptions play = options;
  play.max_targets = std::max(play.max_targets, int(keyframes.size()));
  auto check = [](const Status& status, const char* what) {
    if (!status.IsOk()) {
      throw Error(std::string("play: ") + what + ": " + StatusCodeName(status.Code()) + ": " +
                  status.Message());
    }
  };
  check(player.Init(asset, play), "player");
  check(player.Play(keyframes[0]), "play");
  for (std::size_t i = 1; i < keyframes.size(); ++i) check(player.Queue(keyframes[i]), "queue");
  std::vector<SpriteState> states;
  SpriteState state;
  check(player.Update(0.0f, &state), "update");
  states.push_back(state);
  int hold = -1;
  while (int(states.size()) < max_ticks && hold < hold_ticks) {
    check(player.Update(1.0f / fps, &state), "update");
    states.push_back(state);
    if (hold >= 0 || player.PendingTargetCount() == 0) ++hold;
  }
  return states;
}

std::vector<RgbaImage> RenderStates(SourceFrames& sources, const AssetContents& contents,
                                    const std::vector<SpriteState>& states,
                                    const RenderPathOptions& options, float origin[2]) {
  if (states.empty()) throw Error("render: no frames to draw");
  for (const SpriteState& s : states) {
    if (s.frame < 0 || s.frame >= contents.ShownFrameCount() ||
        s.blend_from_frame >= contents.ShownFrameCount()) {
      throw Error("render: a state names a frame outside the asset");
    }
  }
  // The canvas: the source canvases and every placed frame's box (blended ones too).
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  auto include = [&](int frame, glm::vec2 anchor, glm::vec2 position, float scale) {
    const FrameInfo f = contents.ShownFrame(frame);
    x1 = std::max(x1, double(f.source_width));
    y1 = std::max(y1, double(f.source_height));
    double box[4];
    PlacedBox(f, anchor, position, scale, box);
    x0 = std::min({x0, box[0], box[2]}), x1 = std::max({x1, box[0], box[2]});
    y0 = std::min({y0, box[1], box[3]}), y1 = std::max({y1, box[1], box[3]});
  };
  for (const SpriteState& s : states) {
    include(s.frame, s.anchor, s.position, s.scale);
    if (s.blend_weight > 0.0f && s.blend_from_frame >= 0) {
      include(s.blend_from_frame, s.blend_from_anchor, s.blend_from_position, s.blend_from_scale);
    }
  }
  const int ox = int(std::floor(x0)) - options.margin, oy = int(std::floor(y0)) - options.margin;
  const int width = int(std::ceil(x1)) + options.margin - ox;
  const int height = int(std::ceil(y1)) + options.margin - oy;
  if (width > 8192 || height > 8192) {
    throw Error("render: the animation spans " + std::to_string(width) + "x" +
                std::to_string(height) + " pixels (more than 8192 on a side)");
  }
  origin[0] = float(ox), origin[1] = float(oy);
  plot::Colour background = options.background;
  if (background.a == 0) {
    background = sources.Background(states[0].frame);
    if (background.a == 0) background = {255, 255, 255, 255};
  }
  std::vector<RgbaImage> frames;
  frames.reserve(states.size());
  std::vector<float> layer(std::size_t(width) * std::size_t(height) * 4);
  for (const SpriteState& s : states) {
    std::fill(layer.begin(), layer.end(), 0.0f);
    const bool blend = s.blend_weight > 0.0f && s.blend_from_frame >= 0;
    const float w = blend ? std::clamp(s.blend_weight, 0.0f, 1.0f) : 0.0f;
    AddPlaced(sources.Load(s.frame), contents.ShownFrame(s.frame), s.anchor, s.position, s.scale,
              1.0f - w, ox, oy, width, height, layer);
    if (blend) {
      AddPlaced(sources.Load(s.blend_from_frame), contents.ShownFrame(s.blend_from_frame),
                s.blend_from_anchor, s.blend_from_position, s.blend_from_scale, w, ox, oy, width,
                height, layer);
    }
    RgbaImage out(width, height);
    const float bg[3] = {float(background.r), float(background.g), float(background.b)};
    for (std::size_t i = 0, p = 0; i < out.pixels.size(); i += 4, p += 4) {
      const float a = std::min(layer[p + 3], 1.0f);
      for (int c = 0; c < 3; ++c) {
        out.pixels[i + std::size_t(c)] = std::uint8_t(
            std::clamp(std::lround(layer[p + std::size_t(c)] + (1 - a) * bg[c]), 0L, 255L));
      }
      out.pixels[i + 3] = 255;
    }
    frames.push_back(std::move(out));
  }
  return frames;
}

namespace {

using Rgb = std::array<std::uint8_t, 3>;

// A global palette for all frames: the exact colours when there are at most 256, otherwise a
// median cut over a 5-bit-per-channel histogram. `index_of` maps a colour to its entry.
class Palette {
 public:
  explicit Palette(const std::vector<RgbaImage>& frames) {
    std::unordered_map<std::uint32_t, int> exact;
    bool few = true;
    for (const RgbaImage& f : frames) {
      for (std::size_t i = 0; few && i < f.pixels.size(); i += 4) {
        const std::uint32_t key = Key(&f.pixels[i]);
        if (exact.emplace(key, int(exact.size())).second && exact.size() > 256) few = false;
      }
      if (!few) break;
    }
    if (few) {
      colours_.resize(exact.size());
      for (const auto& [key, index] : exact) {
        colours_[index] = {std::uint8_t(key >> 16), std::uint8_t(key >> 8), std::uint8_t(key)};
      }
      exact_ = std::move(exact);
      return;
    }
    // Median cut over 32768 bins, each holding its count and colour sums.
    std::vector<std::array<double, 4>> bins(32768, {0, 0, 0, 0});
    for (const RgbaImage& f : frames) {
      for (std::size_t i = 0; i < f.pixels.size(); i += 4) {
        auto& b = bins[Bin(&f.pixels[i])];
        b[0] += f.pixels[i], b[1] += f.pixels[i + 1], b[2] += f.pixels[i + 2], b[3] += 1;
      }
    }
    std::vector<int> used;
    for (int i = 0; i < 32768; ++i) {
      if (bins[i][3] > 0) used.push_back(i);
    }
    struct Box {
      std::vector<int> bins;
      double count = 0;
      int longest = 0;
      int range = 0;
    };
    auto measure = [&](Box& box) {
      int lo[3] = {31, 31, 31}, hi[3] = {0, 0, 0};
      box.count = 0;
      for (int b : box.bins) {
        const int c[3] = {b >> 10, (b >> 5) & 31, b & 31};
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
        box.count += bins[b][3];
      }
      box.longest = 0;
      for (int k = 1; k < 3; ++k) {
        if (hi[k] - lo[k] > hi[box.longest] - lo[box.longest]) box.longest = k;
      }
      box.range = hi[box.longest] - lo[box.longest];
    };
    std::vector<Box> boxes(1);
    boxes[0].bins = used;
    measure(boxes[0]);
    while (boxes.size() < 256) {
      // Split the box with the most pixels times extent that can still be split.
      int best = -1;
      double best_score = 0;
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        const double score = boxes[i].range > 0 ? boxes[i].count * boxes[i].range : 0;
        if (score > best_score) best = int(i), best_score = score;
      }
      if (best < 0) break;
      Box& box = boxes[best];
      const int axis = box.longest;
      auto channel = [axis](int b) {
        return axis == 0 ? b >> 10 : axis == 1 ? (b >> 5) & 31 : b & 31;
      };
      std::sort(box.bins.begin(), box.bins.end(),
                [&](int a, int b) { return channel(a) < channel(b); });
      double half = 0;
      std::size_t cut = 0;
      while (cut + 1 < box.bins.size() && half + bins[box.bins[cut]][3] <= box.count / 2) {
        half += bins[box.bins[cut++]][3];
      }
      cut = std::max<std::size_t>(cut, 1);
      Box other;
      other.bins.assign(box.bins.begin() + long(cut), box.bins.end());
      box.bins.resize(cut);
      measure(box);
      measure(other);
      boxes.push_back(std::move(other));
    }
    lookup_.assign(32768, -1);
    for (const Box& box : boxes) {
      double sum[4] = {0, 0, 0, 0};
      for (int b : box.bins) {
        for (int k = 0; k < 4; ++k) sum[k] += bins[b][k];
      }
      for (int b : box.bins) lookup_[b] = int(colours_.size());
      colours_.push_back({std::uint8_t(std::lround(sum[0] / sum[3])),
                          std::uint8_t(std::lround(sum[1] / sum[3])),
                          std::uint8_t(std::lround(sum[2] / sum[3]))});
    }
  }

  const std::vector<Rgb>& colours() const { return colours_; }

  std::uint8_t IndexOf(const std::uint8_t* rgb) const {
    if (!exact_.empty()) return std::uint8_t(exact_.at(Key(rgb)));
    return std::uint8_t(lookup_[Bin(rgb)]);
  }

 private:
  static std::uint32_t Key(const std::uint8_t* p) {
    return std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2];
  }
  static int Bin(const std::uint8_t* p) {
    return (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3);
  }

  std::vector<Rgb> colours_;
  std::unordered_map<std::uint32_t, int> exact_;
  std::vector<int> lookup_;
};

// GIF's variable-width LZW with 8-bit symbols, codes up to 12 bits, packed LSB first into
// sub-blocks of at most 255 bytes.
class LzwEncoder {
 public:
  explicit LzwEncoder(std::string* out) : out_(out), table_(4096 * 256, 0) {}

  void Encode(const std::vector<std::uint8_t>& symbols) {
    out_->push_back(char(8));  // minimum code size
    Reset();
    Emit(kClear);
    int prefix = -1;
    for (std::uint8_t s : symbols) {
      if (prefix < 0) {
        prefix = s;
        continue;
      }
      const std::size_t slot = std::size_t(prefix) * 256 + s;
      const std::uint32_t entry = table_[slot];
      if ((entry >> 12) == generation_) {
        prefix = int(entry & 0xFFF);
        continue;
      }
      Emit(prefix);
      table_[slot] = generation_ << 12 | std::uint32_t(next_);
      // Widen once the code just assigned needs another bit; start over when the table is full.
      if (next_ >= (1 << width_)) ++width_;
      if (next_ == 4095) {
        Emit(kClear);
        Reset();
      } else {
        ++next_;
      }
      prefix = s;
    }
    if (prefix >= 0) Emit(prefix);
    Emit(kEnd);
    if (bit_count_ > 0) Byte(std::uint8_t(bits_ & 0xFF));
    bits_ = 0;
    bit_count_ = 0;
    Flush();
    out_->push_back(char(0));  // block terminator
  }

 private:
  static constexpr int kClear = 256, kEnd = 257;

  void Reset() {
    ++generation_;
    next_ = 258;
    width_ = 9;
  }
  void Emit(int code) {
    bits_ |= std::uint32_t(code) << bit_count_;
    bit_count_ += width_;
    while (bit_count_ >= 8) {
      Byte(std::uint8_t(bits_ & 0xFF));
      bits_ >>= 8;
      bit_count_ -= 8;
    }
  }
  void Byte(std::uint8_t b) {
    block_.push_back(char(b));
    if (block_.size() == 255) Flush();
  }
  void Flush() {
    if (block_.empty()) return;
    out_->push_back(char(block_.size()));
    out_->append(block_);
    block_.clear();
  }

  std::string* out_;
  std::vector<std::uint32_t> table_;  // (generation << 12 | code) per (prefix, symbol)
  std::uint32_t generation_ = 0;
  int next_ = 258;
  int width_ = 9;
  std::uint32_t bits_ = 0;
  int bit_count_ = 0;
  std::string block_;
};

void Put16(std::string* out, int v) {
  out->push_back(char(v & 0xFF));
  out->push_back(char((v >> 8) & 0xFF));
}

}  // namespace

void WriteAnimatedGif(const std::string& path, const std::vector<RgbaImage>& frames,
                      int delay_centiseconds) {
  if (frames.empty()) throw Error(path + ": no frames to write");
  const int w = frames[0].width, h = frames[0].height;
  if (w <= 0 || h <= 0 || w > 65535 || h > 65535) throw Error(path + ": bad frame size");
  for (const RgbaImage& f : frames) {
    if (f.width != w || f.height != h) throw Error(path + ": frames differ in size");
  }
  const Palette palette(frames);
  std::string out = "GIF89a";
  Put16(&out, w);
  Put16(&out, h);
  out.push_back(char(0xF7));  // global colour table of 256 entries, 8 bits of colour resolution
  out.push_back(char(0));     // background colour index
  out.push_back(char(0));     // pixel aspect ratio
  for (int i = 0; i < 256; ++i) {
    const Rgb c = i < int(palette.colours().size()) ? palette.colours()[i] : Rgb{0, 0, 0};
    out.append({char(c[0]), char(c[1]), char(c[2])});
  }
  // Loop forever (NETSCAPE2.0 application extension).
  out.append("\x21\xFF\x0BNETSCAPE2.0\x03\x01", 16);
  Put16(&out, 0);
  out.push_back(char(0));
  LzwEncoder lzw(&out);
  std::vector<std::uint8_t> indices(std::size_t(w) * h);
  for (const RgbaImage& f : frames) {
    // Graphic control: disposal 1 (leave in place; every frame covers the canvas), no
    // transparency.
    out.append("\x21\xF9\x04\x04", 4);
    Put16(&out, std::max(2, delay_centiseconds));
    out.push_back(char(0));
    out.push_back(char(0));
    // Image descriptor: the whole canvas, no local table, not interlaced.
    out.push_back(char(0x2C));
    Put16(&out, 0);
    Put16(&out, 0);
    Put16(&out, w);
    Put16(&out, h);
    out.push_back(char(0));
    for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = palette.IndexOf(&f.pixels[i * 4]);
    lzw.Encode(indices);
  }
  out.push_back(char(0x3B));
  WriteFileAtomically(path, out);
}

}  // namespace ctex::bake
