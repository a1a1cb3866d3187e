// SPDX-License-Identifier: MIT
// Made inbetweens in the bake (docs/INBETWEENS.md): which steps of the baked paths get them, and
// making them from the frames' source pixels into AssetContents::made_steps.
#pragma once

#include <string>
#include <vector>

#include "ctex/bake/asset.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// What the bake makes inbetweens for.
struct MadeStepOptions {
  /// The most inbetweens one step may get, [0, 64]; 0 makes none (`--inbetweens`).
  int most = 0;
  /// The most steps that get them, largest gain first, [1, 1 << 20] (`--inbetween-steps`): bounds
  /// the bake time (a step costs about 0.1 to 1 s) and the atlas area.
  int max_steps = 256;
  /// The made frames' trimmed area at most this times the drawn frames' (`--inbetween-area`),
  /// [0, 1000]: the steps are made in order until the next would pass it, so the atlas grows
  /// by about this share at most.
  double max_area = 1.0;
  /// Steps the runtime fills with drawn frames (a jump ahead in the clip within this many frames,
  /// ResequenceOptions::fill_window) are left alone; [1, 1024].
  int fill_window = 8;

  /// Throws Error naming the first option out of range.
  void Validate() const;
};

/// One step of the baked paths whose continuity error is above the good threshold.
struct CostlyStep {
  int from = 0, to = 0;  ///< a -> b, an edge of the graph
  int drawn_next = 0;    ///< p: the frame drawn after a (Asset::NextFrame), a itself at a clip end
  long uses = 0;         ///< (source, target) pairs whose first move it is
  float cost = 0.0f;     ///< its continuity error D(p, b), units of the metric
  /// Every made step must cost at most this (units of the metric): the good threshold, or for a
  /// step out of a pose (PoseSteps) the smaller of good and kPoseStepShare of its cut.
  float target = 0.0f;
};

/// Between two poses every step is a cut however it compares with the drawn steps (a pose sheet
/// has few of them to set good by): a step out of a pose gets made frames when they bring each
/// shown step to at most this share of the cut.
inline constexpr float kPoseStepShare = 0.5f;

/// The steps a -> b that the first-move tables of `contents` take (a first move of some target)
/// whose continuity error is above good (finite): those a drawn frame does not carry on from.
/// Left out: steps Resequence fills with drawn frames (b ahead of a in its clip, at most
/// fill_window frames) and steps between clips of different draw scales. In the order a greedy
/// takes them by what they save the transitions' worst steps: every (source, target)'s table path
/// is followed, and each pick is the step that, made good, lowers the transitions whose worst step
/// it is the most in total (each to the larger of its next worst step and good); then those
/// transitions' next worst steps count. The steps that are no transition's worst follow, largest
/// uses x (cost - good) first (ties by (a, b)). O(N^2) first moves (targets sampled evenly past
/// 2^20 transitions).
std::vector<CostlyStep> CostlyPathSteps(const AssetContents& contents, int fill_window);

/// The steps out of a pose that `taken` does not hold: every edge a -> b of the graph whose a has
/// no drawn next frame but itself (a single pose, the end of a clip that does not loop: p is a
/// itself) and whose continuity error is finite and above 0, between clips of one draw scale,
/// nearest first (by that error; ties by (a, b)), with no uses and the target min(good,
/// kPoseStepShare x the error). A path between two poses that goes through a third is a cut
/// twice; made frames on the direct step let the planner (BakeOptions' paths, planned again with
/// the made steps) go straight. O(edges x taken).
std::vector<CostlyStep> PoseSteps(const AssetContents& contents,
                                  const std::vector<CostlyStep>& taken);

/// What AddMadeSteps did, for a person and for `info`.
struct MadeStepsReport {
  int candidates = 0;  ///< steps considered (path steps, then pose steps; within both budgets)
  int made = 0;        ///< steps that got inbetweens
  /// of those, steps whose warps disagree, made of whole warped drawings
  /// (StepInbetweens::whole_sides: a view change, a part that appears)
  int made_whole_sides = 0;
  int frames = 0;                ///< made frames
  int refused = 0;               ///< steps left as cuts, the sum of the reasons below
  int refused_registration = 0;  ///< a registration did not fit (StepInbetweens::registered)
  int refused_outline = 0;       ///< a made frame draws two outlines or too few
  int refused_abrupt = 0;        ///< even the made steps would be abrupt
  int refused_no_gain = 0;       ///< no spacing beats the cut
  int refused_placement = 0;     ///< b lands off p's canvas
  double seconds = 0;            ///< time spent making them
  double area_share = 0;         ///< made frames' trimmed area over the drawn frames'
  bool stopped_by_area = false;  ///< the area budget left costly steps without inbetweens
};

/// Makes inbetweens for the costly path steps of `contents` (CostlyPathSteps, then PoseSteps, the
/// first max_steps in order, until the made area would pass max_area) and stores them in
/// contents->made_steps (with contents->inbetweens = most), their trimmed pixels appended to
/// `made_pixels` in frame order (for the atlas, which must then be packed from the drawn frames'
/// then these). `frames` is the drawn frames as the bake loaded them, with their trimmed source
/// pixels (LoadOptions::keep_trimmed), `load` the options they were loaded with and `distance`
/// the bake's distance options. Each step a -> b (p drawn after a) puts p and b on one canvas
/// where p's pixels sit where the drawn motion shows p and b's where the jump out of the last
/// made frame shows b (velocity matching, clip alignment, ground anchors: docs/INBETWEENS.md),
/// then MakeStepInbetweens with two measures, every step at most the set's good threshold by
/// both: the set's own metric (each drawing segmented and registered as the drawn frames were,
/// RegisterLike, then ComputeDistances) and the partial Hausdorff distance, whose good is the
/// same share of the cut (good / D(p, b) of the cut's partial Hausdorff distance). A step any of
/// whose made steps is abrupt by either measure stays a cut. The costs stored are the set's
/// metric. Deterministic whatever the thread count. Throws Error for bad options or sizes.
MadeStepsReport AddMadeSteps(const FrameSet& frames, const LoadOptions& load,
                             const DistanceOptions& distance, const MadeStepOptions& options,
                             AssetContents* contents, std::vector<TrimmedFrame>* made_pixels,
                             ProgressSink* progress = nullptr);

}  // namespace ctex::bake
