// SPDX-License-Identifier: MIT
// Internal to the baker's asset readers (asset.cpp, asset_upgrade.cpp): reading the file, and the
// fields of a .ctex root that the runtime's Asset does not expose (generated FlatBuffers
// accessors).
#pragma once

#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/ctex_generated.h"

namespace ctex::bake::internal {

/// Copies the bake parameters, the embedding's curves (residual variances, eigenvalues) and the
/// graph's embedding_weight and temporal flags of `root` into `a` (absent vectors give empty
/// ones). `root` must have passed the FlatBuffers verifier: nothing else is checked, nothing
/// read here is an index.
void ReadFieldsTheRuntimeDoesNotExpose(const schema::Asset& root, AssetContents* a);

/// The contents of the open `asset` (Open verified it): what the runtime exposes through its
/// accessors, the rest through ReadFieldsTheRuntimeDoesNotExpose. Opens nothing, checks nothing.
AssetContents ContentsOf(const ctex::Asset& asset);

/// A FlatBuffers vector copied out; an absent (null) vector gives an empty one.
template <typename T>
std::vector<T> ToVector(const flatbuffers::Vector<T>* v) {
  return v ? std::vector<T>(v->begin(), v->end()) : std::vector<T>();
}

/// The whole file at `path`; throws Error "<path>: cannot open" when it cannot be read.
std::string ReadAssetFile(const std::string& path);

}  // namespace ctex::bake::internal
