// SPDX-License-Identifier: MIT
// ctex-bake export: the atlas as TexturePacker's and Aseprite's JSON (export.h).
#include "ctex/bake/tools/export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/json.h"
#include "ctex/version.h"

namespace ctex::bake {
namespace fs = std::filesystem;

namespace {

std::string Rect(int x, int y, int w, int h) {
  return "{\"x\": " + std::to_string(x) + ", \"y\": " + std::to_string(y) +
         ", \"w\": " + std::to_string(w) + ", \"h\": " + std::to_string(h) + "}";
}

std::string Size(int w, int h) {
  return "{\"w\": " + std::to_string(w) + ", \"h\": " + std::to_string(h) + "}";
}

// A frame's canvas and anchor, drawn (i < N) or made (N + its index among the made frames).
struct FrameCanvas {
  int width = 0, height = 0;
  glm::vec2 anchor{0.0f};
  int clip = 0;  // a made frame's: that of the frame its step leaves
};

// Every frame the atlas holds, drawn then made, with its name: a drawn frame as FrameName names
// it, a made one "<from>-><to>#k" (the k-th inbetween of that step, 1-based).
struct ExportFrames {
  std::vector<FrameCanvas> canvases;
  std::vector<std::string> names;
};

ExportFrames FramesOf(const AssetContents& a) {
  ExportFrames out;
  for (int i = 0; i < int(a.frames.size()); ++i) {
    const FrameInfo& f = a.frames[std::size_t(i)];
    out.canvases.push_back({f.source_width, f.source_height, f.anchor, f.clip});
    out.names.push_back(FrameName(a, i));
  }
  for (const MadeStepData& step : a.made_steps) {
    for (std::size_t k = 0; k < step.frames.size(); ++k) {
      const MadeFrameData& m = step.frames[k];
      out.canvases.push_back({m.width, m.height, m.anchor, a.frames[std::size_t(step.from)].clip});
      out.names.push_back(FrameName(a, step.from) + "->" + FrameName(a, step.to) + "#" +
                          std::to_string(k + 1));
    }
  }
  return out;
}

// The members every format gives a frame, after its name: where it is in the page, how it sits
// in its source canvas, and its anchor as a fraction of that canvas. `pivot` is TexturePacker's
// spelling, `anchor` PixiJS's (Phaser reads either); both hold the same point.
std::string FrameMembers(const AssetContents& a, const FrameCanvas& f, int frame,
                         const std::string& indent) {
  const SpriteData& s = a.atlas->sprites[std::size_t(frame)];
  const bool trimmed = s.trim_x != 0 || s.trim_y != 0 || s.width != f.width || s.height != f.height;
  const std::string pivot = "{\"x\": " + JsonNumber(double(f.anchor.x) / f.width) +
                            ", \"y\": " + JsonNumber(double(f.anchor.y) / f.height) + "}";
  std::string out;
  out += indent + "\"frame\": " + Rect(s.x, s.y, s.width, s.height) + ",\n";
  out += indent + "\"rotated\": false,\n";
  out += indent + "\"trimmed\": " + (trimmed ? "true" : "false") + ",\n";
  out += indent + "\"spriteSourceSize\": " + Rect(s.trim_x, s.trim_y, s.width, s.height) + ",\n";
  out += indent + "\"sourceSize\": " + Size(f.width, f.height) + ",\n";
  out += indent + "\"pivot\": " + pivot + ",\n";
  out += indent + "\"anchor\": " + pivot;
  return out;
}

// "app" and "version" members, each on its own line after `indent`.
std::string App(const std::string& indent) {
  return indent + "\"app\": \"ctex-bake\",\n" + indent +
         "\"version\": " + JsonString(VersionString());
}

// TexturePacker's JSON (Hash) for one page: {"frames": {name: {...}}, "meta": {...}}.
std::string TexturePackerHash(const AssetContents& a, const std::string& image) {
  const AtlasPageData& page = a.atlas->pages[0];
  const ExportFrames frames = FramesOf(a);
  std::string out = "{\n  \"frames\": {\n";
  bool first = true;
  for (int i = 0; i < int(frames.names.size()); ++i) {
    if (!first) out += ",\n";
    first = false;
    out += "    " + JsonString(frames.names[std::size_t(i)]) + ": {\n" +
           FrameMembers(a, frames.canvases[std::size_t(i)], i, "      ") + "\n    }";
  }
  // PixiJS's Spritesheet makes an AnimatedSprite's frame list of each entry.
  out += "\n  },\n  \"animations\": {\n";
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    const ClipInfo& clip = a.clips[c];
    out += "    " + JsonString(clip.name) + ": [";
    for (int k = 0; k < clip.frame_count; ++k) {
      out += (k ? ", " : "") + JsonString(FrameName(a, clip.first_frame + k));
    }
    out += std::string("]") + (c + 1 < a.clips.size() ? ",\n" : "\n");
  }
  out += "  },\n  \"meta\": {\n" + App("    ") + ",\n";
  out += "    \"image\": " + JsonString(image) + ",\n";
  out += "    \"format\": \"RGBA8888\",\n";
  out += "    \"size\": " + Size(page.width, page.height) + ",\n";
  out += "    \"scale\": \"1\"\n  }\n}\n";
  return out;
}

// Phaser 3's multiatlas (TexturePacker's "Phaser 3" multipack): one entry per page in
// "textures", each with its image and its frames as an array named by "filename".
std::string TexturePackerMulti(const AssetContents& a, const std::vector<std::string>& images) {
  const ExportFrames frames = FramesOf(a);
  std::string out = "{\n  \"textures\": [\n";
  for (std::size_t p = 0; p < a.atlas->pages.size(); ++p) {
    const AtlasPageData& page = a.atlas->pages[p];
    out += "    {\n      \"image\": " + JsonString(images[p]) + ",\n";
    out += "      \"format\": \"RGBA8888\",\n";
    out += "      \"size\": " + Size(page.width, page.height) + ",\n";
    out += "      \"scale\": 1,\n      \"frames\": [\n";
    bool first = true;
    for (int i = 0; i < int(frames.names.size()); ++i) {
      if (a.atlas->sprites[std::size_t(i)].page != int(p)) continue;
      if (!first) out += ",\n";
      first = false;
      out += "        {\n          \"filename\": " + JsonString(frames.names[std::size_t(i)]) +
             ",\n" + FrameMembers(a, frames.canvases[std::size_t(i)], i, "          ") +
             "\n        }";
    }
    out += std::string("\n      ]\n    }") + (p + 1 < a.atlas->pages.size() ? ",\n" : "\n");
  }
  out += "  ],\n  \"meta\": {\n" + App("    ") + "\n  }\n}\n";
  return out;
}

// Aseprite's JSON Array: frames in order, named by their global index (what Phaser's
// createFromAseprite looks a tag's frames up by), and one frame tag per clip.
std::string Aseprite(const AssetContents& a, const std::string& image) {
  const AtlasPageData& page = a.atlas->pages[0];
  const ExportFrames frames = FramesOf(a);
  const int count = int(frames.names.size());
  std::string out = "{\n  \"frames\": [\n";
  for (int i = 0; i < count; ++i) {
    const FrameCanvas& f = frames.canvases[std::size_t(i)];
    const long duration = std::lround(1000.0 / double(a.clips[std::size_t(f.clip)].fps));
    out += "    {\n      \"filename\": " + JsonString(std::to_string(i)) + ",\n" +
           FrameMembers(a, f, i, "      ") + ",\n      \"duration\": " + std::to_string(duration) +
           "\n    }" + (i + 1 < count ? ",\n" : "\n");
  }
  out += "  ],\n  \"meta\": {\n" + App("    ") + ",\n";
  out += "    \"image\": " + JsonString(image) + ",\n";
  out += "    \"format\": \"RGBA8888\",\n";
  out += "    \"size\": " + Size(page.width, page.height) + ",\n";
  out += "    \"scale\": \"1\",\n    \"frameTags\": [\n";
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    const ClipInfo& clip = a.clips[c];
    out += "      {\"name\": " + JsonString(clip.name) +
           ", \"from\": " + std::to_string(clip.first_frame) +
           ", \"to\": " + std::to_string(clip.first_frame + clip.frame_count - 1) +
           ", \"direction\": \"forward\"" + (clip.loops ? "" : ", \"repeat\": \"1\"") + "}" +
           (c + 1 < a.clips.size() ? ",\n" : "\n");
  }
  out += "    ],\n    \"layers\": [],\n    \"slices\": []\n  }\n}\n";
  return out;
}

std::string ReadFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": " + what + " not found");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path.string() + ": cannot read " + what);
  return bytes;
}

}  // namespace

const char* ExportFormatName(ExportFormat format) {
  return format == ExportFormat::kAseprite ? "aseprite" : "texturepacker";
}

ExportFormat ParseExportFormat(std::string_view name) {
  if (name == "texturepacker") return ExportFormat::kTexturePacker;
  if (name == "aseprite") return ExportFormat::kAseprite;
  throw Error("export format '" + std::string(name) + "' is not known (texturepacker or aseprite)");
}

std::string ExportJson(const AssetContents& contents, ExportFormat format,
                       const std::vector<std::string>& images) {
  if (!contents.atlas || contents.atlas->pages.empty()) {
    throw Error(
        "the asset has no atlas to export (baked without one, or upgraded without its "
        "source frames)");
  }
  const AtlasContents& atlas = *contents.atlas;
  if (images.size() != atlas.pages.size()) {
    throw Error("export: " + std::to_string(images.size()) + " image names for " +
                std::to_string(atlas.pages.size()) + " atlas pages");
  }
  if (format == ExportFormat::kAseprite) {
    if (atlas.pages.size() > 1) {
      throw Error("aseprite: the atlas has " + std::to_string(atlas.pages.size()) +
                  " pages and Aseprite's JSON names one image");
    }
    return Aseprite(contents, images[0]);
  }
  return atlas.pages.size() == 1 ? TexturePackerHash(contents, images[0])
                                 : TexturePackerMulti(contents, images);
}

ExportedFiles ExportAtlas(const std::string& asset_path, const AssetContents& contents,
                          ExportFormat format, const std::string& json_path) {
  // Refuse what cannot be exported before writing any page.
  std::vector<std::string> images;
  if (contents.atlas) {
    for (const AtlasPageData& page : contents.atlas->pages) images.push_back(page.name);
  }
  const std::string json = ExportJson(contents, format, images);
  ExportedFiles written;
  written.json = json_path;
  const fs::path json_dir = fs::absolute(fs::path(json_path)).parent_path();
  const fs::path asset_dir = fs::absolute(fs::path(asset_path)).parent_path();
  std::error_code ec;
  const bool same_folder = fs::equivalent(json_dir, asset_dir, ec);
  for (const AtlasPageData& page : contents.atlas->pages) {
    const fs::path beside_asset = asset_dir / page.name;
    if (page.png.empty() && same_folder) {
      // Already where meta.image points.
      if (!fs::is_regular_file(beside_asset, ec)) {
        throw Error(beside_asset.string() + ": atlas page not found beside the asset");
      }
      continue;
    }
    const std::string bytes =
        page.png.empty() ? ReadFile(beside_asset, "atlas page (beside the asset)") : page.png;
    const std::string target = (json_dir / page.name).string();
    WriteFileAtomically(target, bytes);
    written.pages.push_back(target);
  }
  WriteFileAtomically(json_path, json);
  return written;
}

}  // namespace ctex::bake
