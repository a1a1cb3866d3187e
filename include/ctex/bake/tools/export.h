// SPDX-License-Identifier: MIT
// An asset's atlas written for existing sprite importers (ctex-bake export): TexturePacker's JSON
// and Aseprite's JSON, which Phaser, PixiJS, Godot and Unity importers read. docs/ENGINES.md,
// "Exports", describes both files field by field.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ctex/bake/asset.h"

namespace ctex::bake {

/// The JSON layouts `ctex-bake export` writes.
enum class ExportFormat {
  /// TexturePacker's "JSON (Hash)": frames keyed "clip:index"; with several pages Phaser 3's
  /// multiatlas form ({"textures": [...]}, each page's frames an array with "filename").
  kTexturePacker,
  /// Aseprite's "JSON Array": frames in global order named by their decimal global index, with
  /// durations, and meta.frameTags one per clip. One image only.
  kAseprite,
};

/// "texturepacker" or "aseprite" (static).
const char* ExportFormatName(ExportFormat format);

/// The format named `name` ("texturepacker" or "aseprite"); throws Error listing both otherwise.
ExportFormat ParseExportFormat(std::string_view name);

// Frames are named in exports by FrameName (ctex/bake/frameset.h): "<clip>:<index in clip>",
// which ctex::Asset::FindFrame resolves back to the frame.

/// The JSON text of `contents`' atlas in `format`; `images[p]` is the file name meta.image gives
/// page p (relative to the JSON's folder), one per page. Made inbetweens (format 6) follow the
/// drawn frames, in frame order: TexturePacker names one "<from>-><to>#k" ("walk:3->jump:8#1",
/// the k-th of that step), Aseprite by its frame index N + i as the runtime numbers it; they are in
/// no animation or frame tag. Deterministic. Throws Error when the
/// asset has no atlas, when `images` does not hold one name per page, or for kAseprite when the
/// atlas has several pages (Aseprite's JSON names one image).
std::string ExportJson(const AssetContents& contents, ExportFormat format,
                       const std::vector<std::string>& images);

/// What ExportAtlas wrote.
struct ExportedFiles {
  std::string json;                ///< the JSON file
  std::vector<std::string> pages;  ///< page PNGs written beside it (none when already there)
};

/// Writes the export of the asset read from `asset_path` (`contents`) to `json_path` with its
/// pages beside it: embedded pages are written out as their page names; pages beside the asset
/// are referred to by name when the JSON goes into the asset's folder, else copied beside the
/// JSON, so the JSON and the images it names always sit in one folder. Every file goes through a
/// temporary renamed into place, the pages first and the JSON last. Throws Error as ExportJson
/// does, or naming the page or file that cannot be read or written.
ExportedFiles ExportAtlas(const std::string& asset_path, const AssetContents& contents,
                          ExportFormat format, const std::string& json_path);

}  // namespace ctex::bake
