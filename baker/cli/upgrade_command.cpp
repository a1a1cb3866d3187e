// SPDX-License-Identifier: MIT
// `ctex-bake upgrade`: an asset of an older format rewritten in the newest; its atlas packed from
// its source images when they are found.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "atlas_options.h"
#include "command.h"
#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/asset_files.h"
#include "ctex/bake/asset_upgrade.h"
#include "ctex/bake/atlas.h"
#include "ctex/bake/error.h"
#include "ctex/bake/tools/source_frames.h"

namespace ctex::bake::cli {
namespace {
namespace fs = std::filesystem;

// The atlas of an asset without one, from its source images found as SourceFrames finds them
// (beside the asset, or where the bake ran). Sets each frame's source_file to the file found.
// Throws Error saying why when a source is missing or no longer matches the asset.
AtlasContents AtlasFromSources(AssetContents& a, const std::string& asset_path,
                               const AtlasOptions& options) {
  const SourceFrames sources(&a, asset_path);
  std::vector<ClipSource> clips;
  for (const ClipInfo& clip : a.clips) {
    ClipSource source;
    source.name = clip.name;
    source.origin = clip.origin;
    for (int k = 0; k < clip.frame_count; ++k) {
      const int i = clip.first_frame + k;
      source.frames.push_back({sources.Resolve(i), a.frames[std::size_t(i)].subimage});
    }
    clips.push_back(std::move(source));
  }
  // The bake's own segmentation, so coverage (and a key colour's removal) is what it was.
  LoadOptions load = a.load_options;
  load.keep_trimmed = true;
  load.clip_scale_auto = false;  // draw scales are the asset's; trimming does not depend on them
  load.clip_scales.clear();
  const FrameSet set = LoadFrameSet(clips, load);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const FrameInfo& was = a.frames[i];
    const FrameInfo& now = set.frames[i];
    const std::string name = "frame " + FrameName(a.clips, was) + " (" + now.source_file + ")";
    if (now.source_width != was.source_width || now.source_height != was.source_height) {
      throw Error(name + ": is " + std::to_string(now.source_width) + "x" +
                  std::to_string(now.source_height) + ", the asset recorded " +
                  std::to_string(was.source_width) + "x" + std::to_string(was.source_height));
    }
    names.push_back(name);
  }
  AtlasContents atlas = PackAtlas(set.trimmed, names, options);
  for (std::size_t i = 0; i < a.frames.size(); ++i)
    a.frames[i].source_file = set.frames[i].source_file;
  return atlas;
}

// A format 5 asset's pages beside it, read so they can be written beside the new one.
void ReadPagesBeside(AtlasContents& atlas, const std::string& asset_path) {
  if (atlas.embedded) return;
  for (AtlasPageData& page : atlas.pages) {
    const fs::path file = fs::path(asset_path).parent_path() / page.name;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string() + ": atlas page not found beside " + asset_path);
    page.png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
}

int RunUpgrade(Args& args) {
  const std::optional<std::string> out = args.String("-o");
  AtlasOptions atlas_options = ParseAtlasOptions(args);
  const std::vector<std::string> positional =
      args.Finish(1, 1, "upgrade old.ctex -o new.ctex [atlas options]");
  if (!out) throw UsageError("upgrade: -o new.ctex is required");
  const std::string& in = positional[0];
  AssetContents a = ReadAssetForUpgrade(in);
  std::string note;
  if (!atlas_options.enabled) a.atlas.reset();
  if (a.atlas) {
    ReadPagesBeside(*a.atlas, in);
    if (atlas_options.embed) a.atlas->embedded = true;
  } else if (!atlas_options.enabled) {
    note = "no atlas (--no-atlas)";
  } else {
    try {
      a.atlas = AtlasFromSources(a, in, atlas_options);
    } catch (const Error& e) {
      note = std::string("no atlas: its source images are needed and ") + e.what();
    }
  }
  // Paths relative to the new asset's folder (asset_files.h); the sources found are real paths.
  StorePathsRelativeTo(a, *out);
  // Through temporary files renamed into place, pages first: the input may be the output.
  const WrittenAssetFiles written = WriteAssetFiles(*out, a);
  std::printf("%s: format %u -> %s: format %u, first moves %zu -> %zu bytes\n", in.c_str(),
              a.format_version, out->c_str(), ctex::kFormatVersion, a.StoredFirstMoveBytes(),
              a.first_moves.Bytes());
  if (a.atlas) std::printf("%s\n", DescribeAtlas(*a.atlas).c_str());
  if (!note.empty()) std::printf("note: %s\n", note.c_str());
  for (const std::string& stale : written.removed) {
    std::printf("removed stale page %s\n", stale.c_str());
  }
  return 0;
}

}  // namespace

const Command kUpgradeCommand = {
    "upgrade",
    "  upgrade old.ctex -o new.ctex [--atlas-max-size N] [--atlas-pot] [--premultiplied]\n"
    "          [--atlas-padding N] [--atlas-extrude N] [--embed-atlas] [--no-atlas]\n"
    "      rewrite an asset of an older format in the newest (same paths; a format 1 table is\n"
    "      compressed with exact shortest paths). An asset without an atlas gets one packed\n"
    "      from its source images when they are found (beside the asset, or where it was\n"
    "      baked), else none, with a note; paths are stored relative to the new asset\n",
    RunUpgrade};

}  // namespace ctex::bake::cli
