// SPDX-License-Identifier: MIT
// Reading assets of older formats, for `ctex-bake upgrade`: the one place that still reads them,
// since the runtime (and ReadAsset, through it) reads only ctex::kFormatVersion.
#pragma once

#include <string>

#include "ctex/bake/asset.h"

namespace ctex::bake {

/// Reads the asset at `path` in any format ctex-bake has written, for `ctex-bake upgrade`: the
/// current one as ReadAsset does; format 5 as the current one without made frames (which it is:
/// format 6 only added optional fields); formats 1 to 4 (which the runtime no longer opens) through
/// the FlatBuffers verifier and their own tables (a format 1 raw table is compressed exactly, in
/// the default frame order, as a bake would; format 2's fixed-width runs are unpacked as stored).
/// Then AssetContents::Validate, so the result can be written with BuildAssetBytes.
/// contents.format_version says which format was read. Throws Error naming `path` on any problem.
AssetContents ReadAssetForUpgrade(const std::string& path);

}  // namespace ctex::bake
