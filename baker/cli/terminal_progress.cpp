// SPDX-License-Identifier: MIT
#include "terminal_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace ctex::bake::cli {

TerminalProgress::TerminalProgress(bool quiet) : quiet_(quiet), tty_(!quiet && ::isatty(2)) {}

void TerminalProgress::BeginStage(const std::string& name, std::int64_t total) {
  stage_ = name;
  total_ = total;
  Draw(0);
}

void TerminalProgress::Advance(std::int64_t done) {
  Draw(done);
}

void TerminalProgress::EndStage(const std::string& name, double seconds) {
  if (tty_) std::fprintf(stderr, "\r\033[K");
  timings_.push_back({name, seconds});
}

void TerminalProgress::Note(const std::string& text) {
  if (quiet_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "note: %s\n", text.c_str());
}

void TerminalProgress::PrintTimings() const {
  if (quiet_ || timings_.empty()) return;
  double total = 0;
  std::fprintf(stderr, "timings:\n");
  for (const auto& t : timings_) {
    std::fprintf(stderr, "  %-22s %8.3f s\n", t.name.c_str(), t.seconds);
    total += t.seconds;
  }
  std::fprintf(stderr, "  %-22s %8.3f s\n", "total", total);
}

void TerminalProgress::Draw(std::int64_t done) {
  if (!tty_) return;
  constexpr int kWidth = 30;
  if (total_ > 0) {
    const int filled = int(kWidth * std::min<std::int64_t>(done, total_) / total_);
    std::fprintf(stderr, "\r\033[K%-22s [%s%s] %lld/%lld", stage_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
                 static_cast<long long>(done), static_cast<long long>(total_));
  } else {
    std::fprintf(stderr, "\r\033[K%-22s ...", stage_.c_str());
  }
  std::fflush(stderr);
}

}  // namespace ctex::bake::cli
