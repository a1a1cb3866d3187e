// SPDX-License-Identifier: MIT
// The CPU toon renderer's inner loop: posed geometry drawn through a camera into one cartoon
// frame (z-buffered triangles, cel bands, ink outlines, supersampling). docs/RENDER.md.
#pragma once

#include <memory>

#include "ctex/bake/image.h"
#include "ctex/bake/tools/gltf_pose.h"
#include "ctex/bake/tools/render.h"

namespace ctex::bake {

/// Reusable buffers for RenderFrame (a few bytes per sample); one per thread.
class RenderScratch {
 public:
  RenderScratch();
  ~RenderScratch();
  RenderScratch(const RenderScratch&) = delete;
  RenderScratch& operator=(const RenderScratch&) = delete;
  struct Buffers;
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

/// Draws posed geometry (from PoseGeometry with positions_only false) through `camera` into a
/// camera.width x camera.height image. Never throws for valid inputs.
RgbaImage RenderFrame(const Model& model, const PosedGeometry& geometry, const Camera& camera,
                      const RenderOptions& options, RenderScratch* scratch);

}  // namespace ctex::bake
