// SPDX-License-Identifier: MIT
// `ctex-bake upgrade`: an asset of an older format rewritten in the newest, without its frames.
#include <cstdio>

#include "command.h"
#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/asset_upgrade.h"

namespace ctex::bake::cli {
namespace {

int RunUpgrade(Args& args) {
  const std::optional<std::string> out = args.String("-o");
  const std::vector<std::string> positional = args.Finish(1, 1, "upgrade old.ctex -o new.ctex");
  if (!out) throw UsageError("upgrade: -o new.ctex is required");
  const AssetContents a = ReadAssetForUpgrade(positional[0]);
  // Written through a temporary file and renamed: the input may be the output.
  WriteAsset(*out, a);
  std::printf("%s: format %u -> %s: format %u, first moves %zu -> %zu bytes\n",
              positional[0].c_str(), a.format_version, out->c_str(), ctex::kFormatVersion,
              a.StoredFirstMoveBytes(), a.first_moves.Bytes());
  return 0;
}

}  // namespace

const Command kUpgradeCommand = {
    "upgrade",
    "  upgrade old.ctex -o new.ctex\n"
    "      rewrite an asset of an older format in the newest (same paths; no source frames\n"
    "      needed; a format 1 table is compressed with exact shortest paths)\n",
    RunUpgrade};

}  // namespace ctex::bake::cli
