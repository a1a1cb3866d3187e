// SPDX-License-Identifier: MIT
// `ctex-bake render`: toon-rendered frames of a glTF character, one clip folder per animation;
// and its options, which `bake MODEL.glb` reads too.
#pragma once

#include "cli_args.h"
#include "ctex/bake/tools/render.h"

namespace ctex::bake::cli {

/// The help's section on the render options (ends with a newline).
extern const char kRenderOptionsUsage[];

/// Reads the render options: --anim NAME (repeatable), --size N or WxH, --view
/// front|side|three-quarter|yaw=DEG, --elevation DEG, --background #rrggbb, --transparent,
/// --supersample N, --bands 2|3, --outline PX, and --fps F when `with_fps` (bake reads --fps itself
/// as a load option and should copy it into the result). Call before Args::Finish. Throws
/// UsageError naming the option.
RenderOptions ParseRenderOptions(Args& args, bool with_fps);

}  // namespace ctex::bake::cli
