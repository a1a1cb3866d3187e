// SPDX-License-Identifier: MIT
#include "atlas_options.h"

namespace ctex::bake::cli {

AtlasOptions ParseAtlasOptions(Args& args) {
  AtlasOptions atlas;
  if (auto v = args.Int("--atlas-max-size", 64, 16384)) atlas.max_page_size = *v;
  atlas.power_of_two = args.Flag("--atlas-pot");
  atlas.premultiplied = args.Flag("--premultiplied");
  if (auto v = args.Int("--atlas-padding", 0, 1024)) atlas.padding = *v;
  if (auto v = args.Int("--atlas-extrude", 0, 1024)) atlas.extrude = *v;
  atlas.embed = args.Flag("--embed-atlas");
  atlas.enabled = !args.Flag("--no-atlas");
  return atlas;
}

}  // namespace ctex::bake::cli
