// SPDX-License-Identifier: MIT
// An asset written for a path (the CLI's bake and upgrade): the paths it records made relative
// to its folder, its atlas pages beside it, stale pages of an earlier bake removed.
#pragma once

#include <string>
#include <vector>

#include "ctex/bake/asset.h"

namespace ctex::bake {

/// `path` as an asset in `folder` records it: relative to `folder`, '/'-separated (symbolic links
/// resolved first, so "../" climbs the real tree). When no relative path exists (another drive on
/// Windows), the absolute path, '/'-separated.
std::string PathRelativeTo(const std::string& path, const std::string& folder);

/// Makes the paths `contents` records relative to the folder of `asset_path`
/// (PathRelativeTo): each frame's source_file and each clip's origin that names an existing file
/// or folder (names that are not paths, such as "memory", and files that are gone are left as
/// they are). A frame decoded in memory from a model (no source_file, its clip's origin an
/// existing file) records the model file, with subimage = its index in its clip.
void StorePathsRelativeTo(AssetContents& contents, const std::string& asset_path);

/// What WriteAssetFiles did.
struct WrittenAssetFiles {
  std::vector<std::string> pages;    ///< page files written beside the asset
  std::vector<std::string> removed;  ///< stale page files of the earlier asset removed
};

/// Writes `contents` as the asset at `asset_path` with its atlas: the pages are renamed
/// "<stem>.<n>.png" after the asset's file stem; unless embedded, each page's PNG goes beside the
/// asset. Every file is written to a temporary beside its target (WriteFileAtomically) and only
/// when all are complete are they renamed into place, the pages first and the asset last, so a
/// failed write leaves an earlier asset and its pages as they were. Then the pages an earlier
/// asset at that path named (read before writing; an unreadable one names none) and the new one
/// does not are removed. Throws Error naming the file that could not be written.
WrittenAssetFiles WriteAssetFiles(const std::string& asset_path, AssetContents contents);

}  // namespace ctex::bake
