// SPDX-License-Identifier: MIT
// A CPU toon renderer for glTF characters: one orthographic camera framed on the animated bounds
// of every selected clip, z-buffered triangles, cel shading in flat bands from a key light, ink
// outlines from depth and normal discontinuities, supersampled anti-aliasing. Rules and
// rationale: docs/RENDER.md.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "ctex/bake/bake.h"
#include "ctex/bake/image.h"
#include "ctex/bake/progress.h"
#include "ctex/bake/tools/gltf.h"

namespace ctex::bake {

/// How a model is drawn. Plain data; Validate() checks it.
struct RenderOptions {
  int width = 256;    ///< output pixels, [16, 4096]
  int height = 256;   ///< output pixels, [16, 4096]
  float fps = 24.0f;  ///< frames sampled per second of animation, (0, 1000]
  /// Camera direction: yaw about +Y in degrees (0 = in front, looking at the model's +Z face;
  /// 90 = from the model's +X side), elevation above the horizon in degrees, [-89, 89].
  float yaw_degrees = 45.0f;
  float elevation_degrees = 10.0f;
  std::array<std::uint8_t, 3> background = {255, 255, 255};  ///< sRGB, when opaque
  bool transparent = false;    ///< alpha = coverage (straight alpha) instead of the background
  int supersample = 3;         ///< samples per pixel along each axis, [1, 8]
  int bands = 3;               ///< cel-shading bands, 2 or 3
  float outline_width = 1.5f;  ///< ink line width in output pixels, [0, 8]; 0 draws none
  float margin = 0.04f;        ///< empty border on each side, fraction of the image, [0, 0.4]
  /// Animations to render, by full name or by the part after the last '|' (Blender's
  /// "Armature|Action"); empty renders every animation in file order.
  std::vector<std::string> animations;

  /// Throws Error naming the first field out of range ("render: supersample must be ...").
  void Validate() const;
};

/// Parses "front" (yaw 0), "side" (yaw 90), "three-quarter" (yaw 45) or "yaw=DEG" into
/// options->yaw_degrees. Throws Error quoting `text` otherwise.
void ParseView(const std::string& text, RenderOptions* options);

/// Parses "#rrggbb" (or "rrggbb") into an sRGB colour. Throws Error quoting `text` otherwise.
std::array<std::uint8_t, 3> ParseColour(const std::string& text);

/// An orthographic camera. World point p maps to output pixel coordinates
/// x = width / 2 + dot(p - center, right) * pixels_per_unit,
/// y = height / 2 - dot(p - center, up) * pixels_per_unit (y down, pixel (i, j)'s centre at
/// (i + 0.5, j + 0.5)), and depth dot(p - center, toward_viewer) (larger is nearer).
struct Camera {
  glm::vec3 right{1, 0, 0};
  glm::vec3 up{0, 1, 0};
  glm::vec3 toward_viewer{0, 0, 1};
  glm::vec3 center{0.0f};
  float pixels_per_unit = 1.0f;
  int width = 0;
  int height = 0;

  /// (x, y) in output pixels and depth, as above.
  glm::vec3 Project(const glm::vec3& p) const;
};

/// The clip name a file's animation gets: the part after the last '|', with characters that
/// are not safe in a file name replaced by '_' and trailing '_' dropped ("clip<i>" if empty).
std::string ClipName(const std::string& animation_name, int index);

/// Indices of the animations `options.animations` selects, in the order given (file order when
/// empty). Throws Error naming the model, the unknown name and the names available.
std::vector<int> SelectAnimations(const Model& model, const RenderOptions& options);

/// Sample times of animation `animation` at `fps`: start, start + 1/fps, ... up to its end. The
/// end key is included only when the clip does not loop (its first and last poses differ), so a
/// cycle is not drawn twice. A model without animations (`animation` -1) has one time, 0.
std::vector<float> ClipTimes(const Model& model, int animation, float fps);

/// Frames every selected clip once: the view direction from `options`, the centre and scale from
/// the projected bounds of every posed vertex over every sample time of `animations`, so that
/// bounds fill the image less `options.margin` on each side. Throws Error naming the model when
/// it draws no geometry.
Camera FrameModel(const Model& model, const std::vector<int>& animations,
                  const RenderOptions& options);

/// One rendered clip.
struct RenderedClip {
  std::string name;          ///< ClipName of the animation (unique within the model)
  int animation = -1;        ///< index into Model::animations, -1 for the rest pose
  std::vector<float> times;  ///< seconds, one per frame
  std::vector<RgbaImage> frames;
};

/// Renders every selected clip of `model` in memory, frames in parallel (OpenMP), with one
/// camera from FrameModel. A model without animations yields one clip "rest" of one frame.
/// Throws Error (options, unknown animation names, nothing to draw). `progress` may be null.
std::vector<RenderedClip> RenderModel(const Model& model, const RenderOptions& options,
                                      ProgressSink* progress = nullptr);

/// One clip folder written by RenderModelToFolder.
struct ClipFolder {
  std::string name;    ///< the clip name DiscoverClips will read back
  std::string folder;  ///< frames_dir/<NN>_<name>
  int frame_count = 0;
};

/// Loads `model_path` and writes each selected clip as frames_dir/<NN>_<name>/<name>_<n>.png
/// (NN the clip's 2-digit position, which keeps DiscoverClips' folder order equal to the
/// animation order; n from 1). Creates frames_dir; replaces files of the same names. Each PNG is
/// written atomically. Returns the clips in order. Throws Error as LoadModel and RenderModel, or
/// naming a file that cannot be written.
std::vector<ClipFolder> RenderModelToFolder(const std::string& model_path,
                                            const std::string& frames_dir,
                                            const RenderOptions& options,
                                            ProgressSink* progress = nullptr);

/// Bake's renderer for glTF models (.glb, .gltf): loads the model and renders every selected clip
/// in memory with `options` (its fps replaced by the bake's), one ClipSource per clip with
/// decoded images (alpha per options.transparent), origin the model path.
class GltfModelRenderer : public ModelRenderer {
 public:
  explicit GltfModelRenderer(RenderOptions options) : options_(std::move(options)) {}
  bool IsModel(const std::string& path) const override;
  std::vector<ClipSource> Render(const std::string& path, float fps,
                                 ProgressSink* progress) const override;

 private:
  RenderOptions options_;
};

}  // namespace ctex::bake
