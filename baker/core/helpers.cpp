// SPDX-License-Identifier: MIT
#include "helpers.h"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ctex::bake::internal {

void ParallelFor(int count, const std::function<void(int)>& body) {
  std::mutex mutex;
  int failed_index = count;
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < count; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (failed_index < i) continue;
    }
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (i < failed_index) {
        failed_index = i;
        failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
}

void AskForHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

std::string FormatNumber(double value, const char* format) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace ctex::bake::internal
