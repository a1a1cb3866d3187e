// SPDX-License-Identifier: MIT
// Held drawings (duplicates.h).
#include "duplicates.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <unordered_map>

#include "helpers.h"

namespace ctex::bake::internal {

void FindDuplicates(FrameSet& set, const std::vector<std::uint64_t>& hashes,
                    float near_duplicate_rms, ProgressSink* progress) {
  const int n = set.FrameCount(), pixels = set.PixelCount();
  StageTimer stage(progress, "duplicates", n);
  const std::uint8_t* coverage = set.coverage.data();
  auto identical = [&](int a, int b) {
    return std::memcmp(set.ink.col(a).data(), set.ink.col(b).data(), sizeof(float) * pixels) == 0 &&
           std::memcmp(coverage + std::size_t(a) * pixels, coverage + std::size_t(b) * pixels,
                       pixels) == 0;
  };
  auto rms_difference = [&](int a, int b) {
    const float ink = (set.ink.col(a) - set.ink.col(b)).squaredNorm();
    double cover = 0;
    for (int p = 0; p < pixels; ++p) {
      const double d =
          (double(coverage[std::size_t(a) * pixels + p]) - coverage[std::size_t(b) * pixels + p]) /
          255.0;
      cover += d * d;
    }
    return std::sqrt(std::max(double(ink), cover) / pixels);
  };
  std::unordered_map<std::uint64_t, std::vector<int>> buckets;
  std::vector<int> exact_twin(n, -1);
  for (int i = 0; i < n; ++i) {
    auto& bucket = buckets[hashes[i]];
    for (int j : bucket) {
      if (identical(i, j)) {
        exact_twin[i] = j;
        set.duplicates.push_back({j, i, true, 0.0f});
        break;
      }
    }
    if (exact_twin[i] < 0) bucket.push_back(i);
    stage.Add();
  }
  // Each frame against the one before it in its clip, in parallel; reported in frame order.
  std::vector<float> rms(n, -1.0f);
  ParallelFor(n, [&](int i) {
    if (i == 0 || set.frames[i].clip != set.frames[i - 1].clip || exact_twin[i] >= 0) return;
    rms[i] = float(rms_difference(i, i - 1));
  });
  for (int i = 1; i < n; ++i) {
    if (rms[i] >= 0.0f && rms[i] <= near_duplicate_rms) {
      set.duplicates.push_back({i - 1, i, false, rms[i]});
    }
  }
  std::sort(set.duplicates.begin(), set.duplicates.end(),
            [](const DuplicatePair& a, const DuplicatePair& b) {
              return std::tie(a.second, a.first) < std::tie(b.second, b.first);
            });
}

}  // namespace ctex::bake::internal
