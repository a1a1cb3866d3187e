// SPDX-License-Identifier: MIT
// How ctex-bake shows the library's progress: bars on stderr when it is a terminal, notes as they
// come, stage timings at the end.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ctex/bake/progress.h"

namespace ctex::bake::cli {

/// Draws a progress bar per stage on stderr (only when stderr is a terminal), prints notes as
/// "note: ..." lines on stderr and records stage timings for PrintTimings. `quiet` silences all
/// of it.
class TerminalProgress : public ProgressSink {
 public:
  explicit TerminalProgress(bool quiet);

  void BeginStage(const std::string& name, std::int64_t total) override;
  void Advance(std::int64_t done) override;
  void EndStage(const std::string& name, double seconds) override;
  void Note(const std::string& text) override;

  /// Prints "timings:", one line per stage ended so far and their total, on stderr.
  void PrintTimings() const;
  bool quiet() const { return quiet_; }

 private:
  void Draw(std::int64_t done);

  bool quiet_;
  bool tty_;
  std::string stage_;
  std::int64_t total_ = 0;
  std::vector<StageTiming> timings_;
};

}  // namespace ctex::bake::cli
