// SPDX-License-Identifier: MIT
// Atlas packing (atlas.h): dedupe, skyline packing, extrusion, PNG pages.
#include "ctex/bake/atlas.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "ctex/bake/error.h"
#include "helpers.h"

namespace ctex::bake {
namespace fs = std::filesystem;

void AtlasOptions::Validate() const {
  if (max_page_size < 64 || max_page_size > 16384) {
    throw Error("atlas max page size: " + std::to_string(max_page_size) +
                " is outside [64, 16384]");
  }
  if (padding < 0 || padding > 1024) {
    throw Error("atlas padding: " + std::to_string(padding) + " is outside [0, 1024]");
  }
  if (extrude < 0 || extrude > 1024) {
    throw Error("atlas extrude: " + std::to_string(extrude) + " is outside [0, 1024]");
  }
  if (page_stem.empty() || page_stem.find_first_of("/\\") != std::string::npos) {
    throw Error("atlas page stem: '" + page_stem + "' is not a plain file name part");
  }
}

namespace {

// A slot to place: a distinct trimmed image with its extrusion and padding.
struct Slot {
  int width = 0, height = 0;  // content + 2 extrude + padding
  int unique = 0;             // index into the distinct images
};

struct Placement {
  int page = -1;
  int x = 0, y = 0;  // the slot's top-left corner in the page's packing area
};

// Skyline bottom-left packing of one bin: the top edge of the packed area as segments, each
// placement resting on the lowest span that holds it.
class Skyline {
 public:
  Skyline(int width, int height) : width_(width), height_(height) {
    line_.push_back({0, 0, width});
  }

  // Places a w x h slot where its bottom edge ends highest (smallest y + h), then leftmost; false
  // when it fits nowhere.
  bool Place(int w, int h, int* out_x, int* out_y) {
    int best = -1, best_y = 0, best_bottom = std::numeric_limits<int>::max();
    for (std::size_t i = 0; i < line_.size(); ++i) {
      const int x = line_[i].x;
      if (x + w > width_) break;
      int y = 0;
      for (std::size_t j = i; j < line_.size() && line_[j].x < x + w; ++j) {
        y = std::max(y, line_[j].y);
      }
      if (y + h > height_) continue;
      if (y + h < best_bottom) best = int(i), best_y = y, best_bottom = y + h;
    }
    if (best < 0) return false;
    const int x = line_[std::size_t(best)].x;
    // The new segment replaces the spans it covers; a span it covers in part keeps its rest.
    std::vector<Segment> next;
    next.reserve(line_.size() + 2);
    for (const Segment& s : line_) {
      const int end = s.x + s.width;
      if (end <= x || s.x >= x + w) {
        next.push_back(s);
        continue;
      }
      if (s.x < x) next.push_back({s.x, s.y, x - s.x});
      if (s.x <= x) next.push_back({x, best_y + h, w});
      if (end > x + w) next.push_back({x + w, s.y, end - (x + w)});
    }
    line_.clear();
    for (const Segment& s : next) {
      if (!line_.empty() && line_.back().y == s.y) {
        line_.back().width += s.width;
      } else {
        line_.push_back(s);
      }
    }
    *out_x = x;
    *out_y = best_y;
    used_w_ = std::max(used_w_, x + w);
    used_h_ = std::max(used_h_, best_y + h);
    return true;
  }

  int UsedWidth() const { return used_w_; }
  int UsedHeight() const { return used_h_; }

 private:
  struct Segment {
    int x, y, width;
  };
  int width_, height_;
  int used_w_ = 0, used_h_ = 0;
  std::vector<Segment> line_;
};

int PowerOfTwoAtLeast(int v) {
  int p = 1;
  while (p < v) p *= 2;
  return p;
}

int PowerOfTwoAtMost(int v) {
  int p = 1;
  while (p * 2 <= v) p *= 2;
  return p;
}

// Packs `order` (indices into slots) into one bin of area w x h: every slot or none (all = true),
// or as many as fit (the others go to `left`). Returns the placements by slot index.
bool PackBin(const std::vector<Slot>& slots, const std::vector<int>& order, int w, int h, bool all,
             std::vector<Placement>* placed, std::vector<int>* left, int* used_w, int* used_h) {
  Skyline skyline(w, h);
  for (int s : order) {
    int x = 0, y = 0;
    if (skyline.Place(slots[std::size_t(s)].width, slots[std::size_t(s)].height, &x, &y)) {
      if (placed) (*placed)[std::size_t(s)] = {0, x, y};
    } else if (all) {
      return false;
    } else if (left) {
      left->push_back(s);
    }
  }
  *used_w = skyline.UsedWidth();
  *used_h = skyline.UsedHeight();
  return true;
}

// The smallest page (by area, then the longer side) holding every slot of `order`, searched over
// widths and, for each, the least height that packs; `limit` is the packing area's largest side.
// Returns false when they do not fit in limit x limit.
bool SmallestBin(const std::vector<Slot>& slots, const std::vector<int>& order, int limit,
                 int padding, bool power_of_two, std::vector<Placement>* placed, int* page_w,
                 int* page_h) {
  long long area = 0;
  int min_w = 1, min_h = 1;
  for (int s : order) {
    area += (long long)slots[std::size_t(s)].width * slots[std::size_t(s)].height;
    min_w = std::max(min_w, slots[std::size_t(s)].width);
    min_h = std::max(min_h, slots[std::size_t(s)].height);
  }
  // The page a packing area gives: its used part plus the padding at the right and bottom edges
  // (the left and top padding is the packing area's offset), rounded as asked.
  auto page_side = [&](int used) {
    const int side = used + padding;
    return power_of_two ? PowerOfTwoAtLeast(side) : side;
  };
  std::vector<int> widths;
  if (power_of_two) {
    for (int p = PowerOfTwoAtLeast(min_w + padding); p <= limit + padding; p *= 2) {
      widths.push_back(p - padding);
    }
  } else {
    // Widths from the widest slot to the limit, about 6% apart: the page's aspect is free.
    for (double w = min_w; w < limit; w *= 1.06) widths.push_back(int(std::ceil(w)));
    widths.push_back(limit);
  }
  long long best_area = std::numeric_limits<long long>::max();
  int best_side = std::numeric_limits<int>::max();
  bool found = false;
  std::vector<Placement> trial(slots.size());
  for (int w : widths) {
    if (w > limit) continue;
    // Heights: powers of two, or a binary search for the least height that packs.
    int lo = std::max<long long>(min_h, (area + w - 1) / w) > limit
                 ? limit + 1
                 : int(std::max<long long>(min_h, (area + w - 1) / w));
    if (lo > limit) continue;
    int good = -1;
    if (power_of_two) {
      for (int p = PowerOfTwoAtLeast(lo + padding); p <= limit + padding && good < 0; p *= 2) {
        int uw = 0, uh = 0;
        if (PackBin(slots, order, w, p - padding, true, &trial, nullptr, &uw, &uh))
          good = p - padding;
      }
    } else {
      int uw = 0, uh = 0;
      if (!PackBin(slots, order, w, limit, true, nullptr, nullptr, &uw, &uh)) continue;
      int hi = limit;
      while (lo < hi) {
        const int mid = lo + (hi - lo) / 2;
        if (PackBin(slots, order, w, mid, true, nullptr, nullptr, &uw, &uh)) {
          hi = mid;
        } else {
          lo = mid + 1;
        }
      }
      good = hi;
    }
    if (good < 0) continue;
    int uw = 0, uh = 0;
    if (!PackBin(slots, order, w, good, true, &trial, nullptr, &uw, &uh)) continue;
    const int pw = page_side(uw), ph = page_side(uh);
    const long long a = (long long)pw * ph;
    if (a < best_area || (a == best_area && std::max(pw, ph) < best_side)) {
      best_area = a;
      best_side = std::max(pw, ph);
      *page_w = pw;
      *page_h = ph;
      for (int s : order) (*placed)[std::size_t(s)] = trial[std::size_t(s)];
      found = true;
    }
  }
  return found;
}

// Only buckets candidates (equal images are compared whole, sizes included).
std::uint64_t HashImage(const RgbaImage& image) {
  return HashBytes(image.pixels.data(), image.pixels.size()) ^
         ((std::uint64_t(image.width) << 32) | std::uint64_t(image.height));
}

std::uint8_t Premultiply(std::uint8_t c, std::uint8_t a) {
  return std::uint8_t((unsigned(c) * a + 127) / 255);
}

}  // namespace

AtlasContents PackAtlas(const std::vector<TrimmedFrame>& frames,
                        const std::vector<std::string>& names, const AtlasOptions& options) {
  options.Validate();
  if (names.size() != frames.size()) {
    throw Error("atlas: " + std::to_string(names.size()) + " names for " +
                std::to_string(frames.size()) + " frames");
  }
  if (frames.empty()) throw Error("atlas: no frames to pack");
  const int e = options.extrude, pad = options.padding;
  const int max_side =
      options.power_of_two ? PowerOfTwoAtMost(options.max_page_size) : options.max_page_size;
  // The packing area is the page less the padding at its left and top edges: each slot carries
  // the padding at its right and bottom, so neighbours and page edges are `pad` apart.
  const int limit = max_side - pad;

  // Identical trimmed images share one rect.
  std::vector<int> unique_of(frames.size());
  std::vector<int> uniques;  // frame index of each distinct image
  std::unordered_map<std::uint64_t, std::vector<int>> by_hash;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const RgbaImage& image = frames[i].image;
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != std::size_t(image.width) * image.height * 4) {
      throw Error("atlas: " + names[i] + ": no trimmed pixels");
    }
    auto& bucket = by_hash[HashImage(image)];
    int found = -1;
    for (int u : bucket) {
      const RgbaImage& other = frames[std::size_t(uniques[std::size_t(u)])].image;
      if (other.width == image.width && other.height == image.height &&
          other.pixels == image.pixels) {
        found = u;
        break;
      }
    }
    if (found < 0) {
      found = int(uniques.size());
      uniques.push_back(int(i));
      bucket.push_back(found);
    }
    unique_of[i] = found;
  }

  std::vector<Slot> slots(uniques.size());
  for (std::size_t u = 0; u < uniques.size(); ++u) {
    const RgbaImage& image = frames[std::size_t(uniques[u])].image;
    slots[u] = {image.width + 2 * e + pad, image.height + 2 * e + pad, int(u)};
    if (slots[u].width > limit || slots[u].height > limit) {
      throw Error("atlas: " + names[std::size_t(uniques[u])] + ": trimmed to " +
                  std::to_string(image.width) + "x" + std::to_string(image.height) + ", " +
                  std::to_string(image.width + 2 * (e + pad)) + "x" +
                  std::to_string(image.height + 2 * (e + pad)) +
                  " with extrusion and padding, does not fit a page of at most " +
                  std::to_string(max_side) + "x" + std::to_string(max_side) +
                  " (atlas max page size " + std::to_string(options.max_page_size) + ")");
    }
  }
  // Tallest first, then widest, then input order: skyline packing fills rows of similar height.
  std::vector<int> order(slots.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (slots[std::size_t(a)].height != slots[std::size_t(b)].height) {
      return slots[std::size_t(a)].height > slots[std::size_t(b)].height;
    }
    return slots[std::size_t(a)].width > slots[std::size_t(b)].width;
  });

  std::vector<Placement> placed(slots.size());
  std::vector<std::pair<int, int>> page_sizes;
  while (!order.empty()) {
    const int page = int(page_sizes.size());
    std::vector<Placement> here(slots.size());
    std::vector<int> left;
    int uw = 0, uh = 0;
    PackBin(slots, order, limit, limit, false, &here, &left, &uw, &uh);
    int pw = 0, ph = 0;
    if (left.empty()) {
      // The last page: the smallest that holds the rest.
      if (!SmallestBin(slots, order, limit, pad, options.power_of_two, &here, &pw, &ph)) {
        pw = options.power_of_two ? PowerOfTwoAtLeast(uw + pad) : uw + pad;
        ph = options.power_of_two ? PowerOfTwoAtLeast(uh + pad) : uh + pad;
      }
    } else {
      pw = options.power_of_two ? PowerOfTwoAtLeast(uw + pad) : uw + pad;
      ph = options.power_of_two ? PowerOfTwoAtLeast(uh + pad) : uh + pad;
    }
    std::set<int> deferred(left.begin(), left.end());
    for (int s : order) {
      if (deferred.count(s)) continue;
      placed[std::size_t(s)] = {page, here[std::size_t(s)].x + pad, here[std::size_t(s)].y + pad};
    }
    page_sizes.push_back({pw, ph});
    order = std::move(left);
  }

  AtlasContents atlas;
  atlas.padding = pad;
  atlas.extrude = e;
  atlas.premultiplied = options.premultiplied;
  atlas.power_of_two = options.power_of_two;
  atlas.max_page_size = options.max_page_size;
  atlas.embedded = options.embed;
  std::vector<RgbaImage> pages;
  for (std::size_t p = 0; p < page_sizes.size(); ++p) {
    pages.emplace_back(page_sizes[p].first, page_sizes[p].second);
    atlas.pages.push_back({options.page_stem + "." + std::to_string(p) + ".png",
                           page_sizes[p].first,
                           page_sizes[p].second,
                           {}});
  }
  // Each distinct image at its slot, its edges repeated `e` pixels outward (corners included).
  for (std::size_t u = 0; u < slots.size(); ++u) {
    const RgbaImage& image = frames[std::size_t(uniques[u])].image;
    RgbaImage& page = pages[std::size_t(placed[u].page)];
    const int cx = placed[u].x + e, cy = placed[u].y + e;
    for (int y = -e; y < image.height + e; ++y) {
      const int sy = std::clamp(y, 0, image.height - 1);
      for (int x = -e; x < image.width + e; ++x) {
        const int sx = std::clamp(x, 0, image.width - 1);
        const std::uint8_t* src = image.At(sx, sy);
        std::uint8_t* dst = page.At(cx + x, cy + y);
        if (options.premultiplied) {
          for (int c = 0; c < 3; ++c) dst[c] = Premultiply(src[c], src[3]);
          dst[3] = src[3];
        } else {
          std::memcpy(dst, src, 4);
        }
      }
    }
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int u = unique_of[i];
    const RgbaImage& image = frames[i].image;
    atlas.sprites.push_back({placed[std::size_t(u)].page, placed[std::size_t(u)].x + e,
                             placed[std::size_t(u)].y + e, image.width, image.height, frames[i].x,
                             frames[i].y});
  }
  // Pages are independent: encode them in parallel (the costliest step on large sets).
  internal::ParallelFor(int(pages.size()), [&](int p) {
    atlas.pages[std::size_t(p)].png =
        EncodePng(pages[std::size_t(p)], atlas.pages[std::size_t(p)].name);
  });
  return atlas;
}

double AtlasFill(const AtlasContents& atlas) {
  double pages = 0, used = 0;
  for (const AtlasPageData& page : atlas.pages) pages += double(page.width) * page.height;
  std::set<std::tuple<int, int, int>> seen;
  for (const SpriteData& s : atlas.sprites) {
    if (seen.insert({s.page, s.x, s.y}).second) used += double(s.width) * s.height;
  }
  return pages > 0 ? used / pages : 0.0;
}

int AtlasSharedFrames(const AtlasContents& atlas) {
  std::set<std::tuple<int, int, int>> seen;
  for (const SpriteData& s : atlas.sprites) seen.insert({s.page, s.x, s.y});
  return int(atlas.sprites.size() - seen.size());
}

std::string DescribeAtlas(const AtlasContents& atlas) {
  std::ostringstream text;
  text << "atlas: " << atlas.pages.size() << " page" << (atlas.pages.size() == 1 ? "" : "s");
  // Equal sizes once with a count: "2x 2048x2048, 1024x512".
  std::vector<std::pair<std::pair<int, int>, int>> sizes;
  for (const AtlasPageData& page : atlas.pages) {
    if (!sizes.empty() && sizes.back().first == std::make_pair(page.width, page.height)) {
      ++sizes.back().second;
    } else {
      sizes.push_back({{page.width, page.height}, 1});
    }
  }
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    text << (k ? ", " : " ");
    if (sizes[k].second > 1) text << sizes[k].second << "x ";
    text << sizes[k].first.first << "x" << sizes[k].first.second;
  }
  text << " (" << int(std::lround(100.0 * AtlasFill(atlas))) << "% used), " << atlas.sprites.size()
       << " frames (" << AtlasSharedFrames(atlas) << " shared)"
       << ", padding " << atlas.padding << ", extrude " << atlas.extrude << ", "
       << (atlas.premultiplied ? "premultiplied" : "straight") << " alpha"
       << (atlas.power_of_two ? ", power-of-two pages" : "") << ", max page " << atlas.max_page_size
       << ", " << (atlas.embedded ? "embedded" : "beside the asset");
  return text.str();
}

std::string EncodePng(const RgbaImage& image, const std::string& name) {
  if (image.width <= 0 || image.height <= 0)
    throw Error(name + ": refusing to encode an empty image");
  std::vector<unsigned char> buffer;
  OIIO::Filesystem::IOVecOutput proxy(buffer);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw Error(name + ": no PNG writer in OpenImageIO (" + OIIO::geterror() + ")");
  if (!out->supports("ioproxy") || !out->set_ioproxy(&proxy)) {
    throw Error(name + ": OpenImageIO's PNG writer cannot write to memory");
  }
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  // Stored as given (straight or already premultiplied): OpenImageIO must not convert them.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  // Pages ship with the game: zlib's default level, and no row filter (PNG_FILTER_NONE), which
  // on flat cartoon colours and wide transparent areas gave files 9% smaller than libpng's
  // adaptive filters in half the time (a cute-girl page: 853 KB in 0.2 s against 938 KB in 0.4 s).
  spec.attribute("png:compressionLevel", 6);
  spec.attribute("png:filter", 0x08);
  if (!out->open(name, spec)) throw Error(name + ": cannot encode PNG: " + out->geterror());
  if (!out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data())) {
    throw Error(name + ": PNG encoding failed: " + out->geterror());
  }
  if (!out->close()) throw Error(name + ": PNG encoding failed: " + out->geterror());
  return std::string(buffer.begin(), buffer.end());
}

RgbaImage LoadAtlasPage(const AtlasContents& atlas, int page, const std::string& asset_path) {
  if (page < 0 || page >= int(atlas.pages.size())) {
    throw Error(asset_path + ": atlas page " + std::to_string(page) + " out of range");
  }
  const AtlasPageData& data = atlas.pages[std::size_t(page)];
  std::string bytes = data.png;
  std::string name = data.name + " (embedded in " + asset_path + ")";
  if (bytes.empty()) {
    const fs::path file = fs::path(asset_path).parent_path() / data.name;
    name = file.string();
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(name + ": atlas page not found beside the asset");
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  RgbaImage image = ReadRgbaFromBytes(bytes, name);
  if (image.width != data.width || image.height != data.height) {
    throw Error(name + ": is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                ", the asset records " + std::to_string(data.width) + "x" +
                std::to_string(data.height));
  }
  return image;
}

}  // namespace ctex::bake
