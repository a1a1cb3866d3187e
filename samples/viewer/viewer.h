// SPDX-License-Identifier: MIT
// ctex-viewer's panels (Dear ImGui over OpenGL textures): the sprite on its stage, the embedding
// scatter, the planned path's filmstrip, the residual-variance curve and the player's controls.
// See docs/VIEWER.md.
#pragma once

#include <glm/vec2.hpp>

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "ctex/bake/tools/render_path.h"
#include "ctex/bake/tools/report.h"
#include "ctex/player.h"

struct ImDrawList;

namespace ctex::viewer {

/// A rectangle in window pixels (y down).
struct Box {
  float x = 0, y = 0, w = 0, h = 0;
};

/// Where the last Draw put things, for the screenshot test.
struct Layout {
  int frame = -1;
  glm::vec2 sprite_centroid{0.0f};  ///< window pixels: the frame's centroid as drawn
  Box sprite;                       ///< window pixels: the frame's coverage box as drawn
  float crossfade = 0.0f;           ///< weight of a crossfade's outgoing frame drawn too (0: none)
  Box stage, scatter, filmstrip;
  bake::plot::Colour stage_background;
  struct Cell {
    Box band;
    bake::plot::Colour colour;
  };
  std::vector<Cell> cells;  ///< filmstrip cells drawn, with the band colour each should show
  bool plan_drawn = false;  ///< the planned path is drawn over the scatter
};

class Viewer {
 public:
  /// Opens the asset and its source frames (throws bake::Error with one line) and starts the
  /// player on `keyframes[0]` (or frame 0), queueing the rest.
  Viewer(const std::string& asset_path, const std::string& frames_root,
         const std::vector<int>& keyframes);
  ~Viewer();

  const bake::AssetContents& contents() const { return asset_->contents; }
  /// Advances the player by `seconds` and collects its events.
  void Tick(float seconds);
  /// GoTo `frame` now (retargeting a running path), as a click in the embedding does.
  void GoTo(int frame) { Target(frame, false); }
  /// Builds every panel for a window of `width` x `height` pixels (between ImGui::NewFrame and
  /// ImGui::Render).
  void Draw(float width, float height);
  const Layout& layout() const { return layout_; }
  /// The layout as text lines "key values..." (what ctex-viewer-check reads).
  std::string LayoutText() const;

 private:
  unsigned Texture(int frame);     // frame's source canvas (an asset without an atlas)
  unsigned PageTexture(int page);  // an atlas page, straight alpha
  // Draws `frame` as one textured quad, as a game draws it (ctex/asset.h, SpriteRect): source
  // pixel x lands at position + scale * (x - anchor), in object space, then on the screen at
  // screen_offset + screen_scale * that; `tint` multiplies the texture (alpha for a crossfade).
  // From the frame's atlas rect when the asset has an atlas, else its whole source canvas.
  void DrawSprite(ImDrawList* draw, int frame, glm::vec2 position, float scale, glm::vec2 anchor,
                  glm::vec2 screen_offset, float screen_scale, unsigned tint);
  void Restart();  // re-initialises the player after an option change, keeping targets
  void Target(int frame, bool queue);
  void DrawStage(Box box);
  void DrawScatter(Box box);
  void DrawControls(Box box);
  void DrawFilmstrip(Box box);

  std::unique_ptr<bake::OpenedAsset> asset_;
  std::unique_ptr<bake::SourceFrames> sources_;
  Player player_;
  PlayerOptions options_;
  std::vector<unsigned> textures_;        // per frame, without an atlas
  std::vector<unsigned> page_textures_;   // per atlas page
  std::vector<int> pending_;              // targets not yet arrived at, in order
  std::vector<SequenceFrame> last_plan_;  // the latest plan in full, kept after arrival
  std::deque<std::string> log_;
  glm::vec2 object_{0.0f};  // the game object's position (root motion extracted into it)
  glm::vec2 camera_{0.0f};  // source pixel at the stage's top-left corner, relative to object_
  bool camera_set_ = false;
  float view_scale_ = 1.0f;
  bool extract_ = false;
  int arrival_ = 1;  // ArrivalMode index
  float speed_ = 1.0f;
  int transitions_ = 0, abrupt_ = 0;
  Layout layout_;
};

}  // namespace ctex::viewer
