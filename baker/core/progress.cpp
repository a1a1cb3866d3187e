// SPDX-License-Identifier: MIT
#include "ctex/bake/progress.h"

namespace ctex::bake {

void TimingRecorder::BeginStage(const std::string& name, std::int64_t total) {
  if (next_) next_->BeginStage(name, total);
}

void TimingRecorder::Advance(std::int64_t done) {
  if (next_) next_->Advance(done);
}

void TimingRecorder::EndStage(const std::string& name, double seconds) {
  timings_.push_back({name, seconds});
  if (next_) next_->EndStage(name, seconds);
}

void TimingRecorder::Note(const std::string& text) {
  if (next_) next_->Note(text);
}

double TimingRecorder::Seconds(const std::string& name) const {
  double seconds = 0.0;
  for (const StageTiming& t : timings_) {
    if (t.name == name) seconds += t.seconds;
  }
  return seconds;
}

StageTimer::StageTimer(ProgressSink* sink, std::string name, std::int64_t total)
    : sink_(sink), name_(std::move(name)), total_(total), start_(std::chrono::steady_clock::now()) {
  if (sink_) sink_->BeginStage(name_, total_);
}

StageTimer::~StageTimer() {
  Finish();
}

void StageTimer::Add(std::int64_t units) {
  const std::int64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
  if (!sink_ || done < next_report_.load(std::memory_order_relaxed)) return;
  // Only one thread reports at a time; the others skip instead of waiting.
  bool expected = false;
  if (!reporting_.compare_exchange_strong(expected, true, std::memory_order_acquire)) return;
  const std::int64_t step = total_ > 100 ? total_ / 100 : 1;
  next_report_.store(done + step, std::memory_order_relaxed);
  sink_->Advance(done);
  reporting_.store(false, std::memory_order_release);
}

double StageTimer::Finish() {
  if (finished_) return seconds_;
  finished_ = true;
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (sink_) {
    if (total_ > 0) sink_->Advance(total_);
    sink_->EndStage(name_, seconds_);
  }
  return seconds_;
}

}  // namespace ctex::bake
