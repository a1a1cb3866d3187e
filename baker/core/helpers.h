// SPDX-License-Identifier: MIT
// Internal to the baker and its tools: small generic helpers that several stages share.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ctex::bake::internal {

/// Runs body(i) for i in [0, count) in parallel (OpenMP, dynamic schedule); indices above a
/// failing one may be skipped. Rethrows the error of the lowest failing index, so the message does
/// not depend on thread timing.
void ParallelFor(int count, const std::function<void(int)>& body);

/// The median of `values` (the mean of the two middle ones for an even count); 0 when empty.
template <typename T>
T Median(std::vector<T> values) {
  if (values.empty()) return T(0);
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : T(0.5) * (values[n / 2 - 1] + values[n / 2]);
}

/// Asks the kernel to back [data, data + bytes) with huge pages (Linux, transparent huge pages on
/// madvise; elsewhere nothing): large buffers written once, such as the registered images of
/// hundreds of megabytes, cost more to fault in with 4 KiB pages than to fill. Only a hint.
void AskForHugePages(void* data, std::size_t bytes);

/// std::lround(clamp(v, 0, 1) * 255) as a byte, exactly, without the library call (which per
/// pixel is a measurable share of the bake): the sum is exact in double and not negative, so
/// truncation is the rounding half up. NaN gives 0.
inline std::uint8_t UnitToByte(float v) {
  if (!(v > 0.0f)) return 0;
  return std::uint8_t(int(double(std::min(v, 1.0f) * 255.0f) + 0.5));
}

/// `value` printed with the printf `format`, which takes one double ("%.3g", "%.2f").
std::string FormatNumber(double value, const char* format = "%.3g");

}  // namespace ctex::bake::internal
