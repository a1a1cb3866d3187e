// SPDX-License-Identifier: MIT
// Made inbetweens between the single poses of pose sheets (the Kenney platformer characters in
// ../shared/data): for each pair of poses, the worst shown step with inbetweens against the
// straight cut, by the partial Hausdorff distance and by the mean edge distance (the paper's
// Hausdorff approximation), the outline counts of the made frames, and the time. Not a timing
// benchmark: a plain program whose figures go to docs/INBETWEENS.md.
//
// Usage: inbetween_sheets [--pairs all|next] [--most N] [--strips DIR] [POSE_FOLDER ...]
//   --strips DIR: each pair's strip (a, the made frames, b, over white) as DIR/<a>__<b>.png
//   next (default): each pose with the next one in name order; all: every unordered pair.
//   Without folders: every ../shared/data/sprites/kenney-platformer/PNG/*/Poses (skips cleanly
//   when the data is absent).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "centred_canvas.h"
#include "ctex/bake/edges.h"
#include "ctex/bake/image.h"
#include "ctex/bake/inbetween.h"

namespace fs = std::filesystem;
using namespace ctex::bake;

namespace {

double MeanEdgeDistance(const DrawingOutline& a, const DrawingOutline& b) {
  return SymmetricMeanDistance(a.edges.data(), a.distance.data(), b.edges.data(), b.distance.data(),
                               a.width * a.height);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  bool all_pairs = false;
  int most = 6;
  std::vector<fs::path> folders;
  fs::path strips;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--pairs" && i + 1 < argc) {
      all_pairs = std::string(argv[++i]) == "all";
    } else if (arg == "--strips" && i + 1 < argc) {
      strips = argv[++i];
      fs::create_directories(strips);
    } else if (arg == "--most" && i + 1 < argc) {
      most = std::stoi(argv[++i]);
    } else {
      folders.emplace_back(arg);
    }
  }
  if (folders.empty()) {
    const fs::path root = fs::path(CTEX_SHARED_DATA) / "sprites/kenney-platformer/PNG";
    if (!fs::exists(root)) {
      std::printf("inbetween_sheets: %s is absent; nothing to measure\n", root.c_str());
      return 0;
    }
    for (const auto& entry : fs::directory_iterator(root)) {
      if (fs::is_directory(entry.path() / "Poses")) folders.push_back(entry.path() / "Poses");
    }
    std::sort(folders.begin(), folders.end());
  }

  std::vector<double> ratio_partial, ratio_mean, counts, seconds;
  int pairs = 0, made_pairs = 0, frames_made = 0;
  for (const fs::path& folder : folders) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() == ".png") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<RgbaImage> poses;
    int width = 0, height = 0;
    for (const fs::path& file : files) {
      poses.push_back(ReadRgba(file.string()));
      width = std::max(width, poses.back().width);
      height = std::max(height, poses.back().height);
    }
    width += 40;
    height += 40;
    for (RgbaImage& pose : poses) pose = CentredOnCanvas(pose, width, height);
    std::vector<DrawingOutline> outlines;
    for (const RgbaImage& pose : poses) outlines.push_back(OutlineOf(pose));

    std::vector<std::pair<int, int>> todo;
    for (int a = 0; a < int(poses.size()); ++a) {
      if (all_pairs) {
        for (int b = a + 1; b < int(poses.size()); ++b) todo.emplace_back(a, b);
      } else if (a + 1 < int(poses.size())) {
        todo.emplace_back(a, a + 1);
      }
    }
    for (const auto& [a, b] : todo) {
      const double cut_partial = PartialHausdorff(outlines[a], outlines[b]);
      const double cut_mean = MeanEdgeDistance(outlines[a], outlines[b]);
      // Demanding on purpose: every shown step at most half the cut, by the partial Hausdorff.
      const double good = 0.5 * cut_partial;
      const auto start = std::chrono::steady_clock::now();
      const StepInbetweens step = MakeStepInbetweens(
          poses[a], poses[b], most, good, [](const RgbaImage& x, const RgbaImage& y) {
            return PartialHausdorff(OutlineOf(x), OutlineOf(y));
          });
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      ++pairs;
      double worst_partial = cut_partial, worst_mean = cut_mean;
      if (!step.frames.empty()) {
        ++made_pairs;
        frames_made += int(step.frames.size());
        worst_partial = 0;
        worst_mean = 0;
        const DrawingOutline* shown = &outlines[a];
        std::vector<DrawingOutline> made;
        made.reserve(step.frames.size());
        for (const RgbaImage& frame : step.frames) {
          made.push_back(OutlineOf(frame));
          counts.push_back(OutlineCount(made.back(), outlines[a], outlines[b]));
          worst_partial = std::max(worst_partial, PartialHausdorff(*shown, made.back()));
          worst_mean = std::max(worst_mean, MeanEdgeDistance(*shown, made.back()));
          shown = &made.back();
        }
        worst_partial = std::max(worst_partial, PartialHausdorff(*shown, outlines[b]));
        worst_mean = std::max(worst_mean, MeanEdgeDistance(*shown, outlines[b]));
      }
      if (!strips.empty()) {
        std::vector<const RgbaImage*> shown{&poses[a]};
        for (const RgbaImage& frame : step.frames) shown.push_back(&frame);
        shown.push_back(&poses[b]);
        RgbaImage strip(width * int(shown.size()), height);
        for (std::size_t k = 0; k < shown.size(); ++k) {
          for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
              const std::uint8_t* px = shown[k]->At(x, y);
              std::uint8_t* out = strip.At(int(k) * width + x, y);
              for (int c = 0; c < 3; ++c)
                out[c] = std::uint8_t((px[c] * px[3] + 255 * (255 - px[3])) / 255);
              out[3] = 255;
            }
          }
        }
        WriteImage((strips / (files[std::size_t(a)].stem().string() + "__" +
                              files[std::size_t(b)].stem().string() + ".png"))
                       .string(),
                   strip, false);
      }
      ratio_partial.push_back(worst_partial / cut_partial);
      ratio_mean.push_back(worst_mean / cut_mean);
      std::printf("%-28s %-28s made %d  worst/cut: partial %.2f mean %.2f\n",
                  files[std::size_t(a)].filename().c_str(),
                  files[std::size_t(b)].filename().c_str(), int(step.frames.size()),
                  ratio_partial.back(), ratio_mean.back());
    }
  }
  std::printf(
      "\n%d pairs, %d with inbetweens (%d frames, at most %d per step)\n"
      "worst step / cut, partial Hausdorff: median %.2f, p90 %.2f\n"
      "worst step / cut, mean edge distance: median %.2f, p90 %.2f\n"
      "outline count of the made frames: min %.2f, median %.2f, max %.2f\n"
      "seconds per pair: median %.2f, max %.2f\n",
      pairs, made_pairs, frames_made, most, Quantile(ratio_partial, 0.5),
      Quantile(ratio_partial, 0.9), Quantile(ratio_mean, 0.5), Quantile(ratio_mean, 0.9),
      Quantile(counts, 0.0), Quantile(counts, 0.5), Quantile(counts, 1.0), Quantile(seconds, 0.5),
      Quantile(seconds, 1.0));
  return 0;
}
