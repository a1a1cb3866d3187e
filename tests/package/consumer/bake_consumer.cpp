// SPDX-License-Identifier: MIT
// An out-of-tree program linking the installed baker library (ctex::bake from find_package(ctex)):
// bake_consumer ASSET.ctex reads the asset back into plain data and rebuilds its bytes.
#include <cstdio>
#include <exception>

#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bake_consumer ASSET.ctex\n");
    return 2;
  }
  try {
    const ctex::bake::AssetContents contents = ctex::bake::ReadAsset(argv[1]);
    const std::size_t bytes = ctex::bake::BuildAssetBytes(contents).size();
    std::printf("baker: %zu frames, %zu clips, rebuilt %zu bytes\n", contents.frames.size(),
                contents.clips.size(), bytes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bake_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
