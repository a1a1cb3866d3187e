// SPDX-License-Identifier: MIT
// The built-in set rendered in memory, clip by clip, for tests that load it without disk.
#pragma once

#include <string>
#include <vector>

#include "ctex/bake/frameset.h"
#include "ctex/bake/tools/synth.h"

namespace ctex::bake::test {

struct SyntheticClips {
  std::vector<std::vector<RgbaImage>> clips;  ///< frames of each clip, in order
  std::vector<std::string> names;             ///< clip names
  std::vector<SynthFrame> truth;              ///< ground truth per kept frame (image cleared)
};

/// Renders every frame of `options`, leaving out frames [drop_first, drop_first + drop_count)
/// of clip `drop_clip` (none when drop_clip < 0).
inline SyntheticClips RenderSyntheticClips(const SynthOptions& options, int drop_clip = -1,
                                           int drop_first = 0, int drop_count = 0) {
  SyntheticClips out;
  const auto infos = SynthClips(options);
  out.clips.resize(infos.size());
  for (std::size_t c = 0; c < infos.size(); ++c) {
    out.names.push_back(infos[c].name);
    for (int k = 0; k < infos[c].frame_count; ++k) {
      if (int(c) == drop_clip && k >= drop_first && k < drop_first + drop_count) continue;
      SynthFrame frame = RenderSynthFrame(options, infos[c].first_frame + k);
      out.clips[c].push_back(std::move(frame.image));
      frame.image = RgbaImage();
      out.truth.push_back(std::move(frame));
    }
  }
  return out;
}

/// The rendered set loaded as LoadFrameSet would (key-colour segmentation).
inline FrameSet LoadSynthetic(const SyntheticClips& synthetic, const LoadOptions& load = {}) {
  return LoadFrameSetFromImages(synthetic.clips, synthetic.names, load, false);
}

}  // namespace ctex::bake::test
