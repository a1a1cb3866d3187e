// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace ctex::bake {

/// Receives progress, timings and notes from the baker's stages. The library never prints: the
/// CLI implements this to draw progress bars, and a tool embedding the baker may log or ignore.
/// Every method may be called from any thread, but never concurrently with itself: the baker
/// serialises calls. The default implementation ignores everything.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// A stage named `name` starts with `total` units of work (0 when unknown).
  virtual void BeginStage(const std::string& name, std::int64_t total) { (void)name, (void)total; }
  /// `done` of the current stage's `total` units are finished (monotonic within a stage).
  virtual void Advance(std::int64_t done) { (void)done; }
  /// The current stage finished after `seconds` of wall time.
  virtual void EndStage(const std::string& name, double seconds) { (void)name, (void)seconds; }
  /// Something the user should know that is not an error (what connectivity handling did, held
  /// drawings found, ...). One line, no trailing newline.
  virtual void Note(const std::string& text) { (void)text; }
};

/// One stage's wall time, as a sink saw it in EndStage.
struct StageTiming {
  std::string name;
  double seconds = 0.0;
};

/// A sink that records every stage's wall time (in the order the stages ended) and passes all
/// calls on to `next` (may be null). For benchmarks and tools that want the timings as data.
class TimingRecorder : public ProgressSink {
 public:
  explicit TimingRecorder(ProgressSink* next = nullptr) : next_(next) {}
  void BeginStage(const std::string& name, std::int64_t total) override;
  void Advance(std::int64_t done) override;
  void EndStage(const std::string& name, double seconds) override;
  void Note(const std::string& text) override;

  /// The stages ended so far.
  const std::vector<StageTiming>& timings() const { return timings_; }
  /// Total seconds of the stages named `name` (0 when none ended).
  double Seconds(const std::string& name) const;

 private:
  ProgressSink* next_;
  std::vector<StageTiming> timings_;
};

/// Scoped stage: reports BeginStage on construction and EndStage on Finish() or destruction, and
/// throttles Advance calls from parallel loops so the sink sees at most ~100 updates per stage.
/// `sink` may be null (then it only measures).
class StageTimer {
 public:
  StageTimer(ProgressSink* sink, std::string name, std::int64_t total);
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

  /// Adds `units` finished units; thread-safe and cheap (one atomic add, rarely a sink call).
  void Add(std::int64_t units = 1);
  /// Ends the stage now; returns its wall time in seconds. Idempotent.
  double Finish();

 private:
  ProgressSink* sink_;
  std::string name_;
  std::int64_t total_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<std::int64_t> done_{0};
  std::atomic<std::int64_t> next_report_{0};
  std::atomic<bool> reporting_{false};
  bool finished_ = false;
  double seconds_ = 0.0;
};

}  // namespace ctex::bake
