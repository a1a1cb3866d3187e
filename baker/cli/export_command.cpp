// SPDX-License-Identifier: MIT
// `ctex-bake export`: the asset's atlas as TexturePacker's or Aseprite's JSON, for the importers
// engines already have (docs/ENGINES.md, "Exports").
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "ctex/bake/tools/export.h"

namespace ctex::bake::cli {
namespace {
namespace fs = std::filesystem;

int RunExport(Args& args) {
  const std::optional<std::string> out = args.String("-o");
  const std::string format_name = args.String("--format").value_or("texturepacker");
  const bool quiet = args.Flag("--quiet");
  const std::vector<std::string> positional =
      args.Finish(1, 1, "export sprite.ctex [--format texturepacker|aseprite] -o sprite.json");
  if (format_name != "texturepacker" && format_name != "aseprite") {
    throw UsageError("export: --format " + format_name + ": expected texturepacker or aseprite");
  }
  if (!out) throw UsageError("export: -o sprite.json is required");
  if (fs::is_directory(*out)) {
    throw UsageError("export: -o " + *out + " is a folder; name the JSON file to write");
  }
  const ExportFormat format = ParseExportFormat(format_name);
  const std::string& path = positional[0];
  const AssetContents a = ReadAsset(path);
  if (!a.atlas || a.atlas->pages.empty()) {
    throw Error(path + ": no atlas: rebake, or `ctex-bake upgrade` with the frames present");
  }
  const std::size_t pages = a.atlas->pages.size();
  if (format == ExportFormat::kAseprite && pages > 1) {
    throw Error(path + ": has " + std::to_string(pages) +
                " atlas pages and Aseprite's JSON names one image: rebake with a larger "
                "--atlas-max-size (up to 16384) so the frames fit one page, or export "
                "--format texturepacker (Phaser's multiatlas)");
  }
  const ExportedFiles written = ExportAtlas(path, a, format, *out);
  if (quiet) return 0;
  const std::string made =
      a.made_steps.empty() ? "" : " and " + std::to_string(a.MadeFrameCount()) + " made";
  std::printf("wrote %s: %s, %zu frames%s, %zu clips, %zu page%s%s\n", written.json.c_str(),
              ExportFormatName(format), a.frames.size(), made.c_str(), a.clips.size(), pages,
              pages == 1 ? "" : "s",
              format == ExportFormat::kTexturePacker && pages > 1 ? " (multiatlas)" : "");
  for (const std::string& page : written.pages) std::printf("wrote page %s\n", page.c_str());
  return 0;
}

}  // namespace

const Command kExportCommand = {
    "export",
    "  export sprite.ctex [--format texturepacker|aseprite] -o sprite.json [--quiet]\n"
    "      the atlas for existing importers (Phaser, PixiJS, Godot, Unity): TexturePacker's\n"
    "      JSON hash (default; frames \"clip:index\", with several pages Phaser's multiatlas)\n"
    "      or Aseprite's JSON array (frames by global index, one frame tag per clip, one\n"
    "      page only); pages not beside the JSON are written or copied there\n",
    RunExport};

}  // namespace ctex::bake::cli
