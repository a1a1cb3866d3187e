// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "ctex/export.h"

namespace ctex {

/// What went wrong, as a value. The runtime never throws; every fallible call returns a Status.
enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidArgument,  ///< an argument is out of range (frame index, option, null pointer)
  kBufferTooSmall,   ///< a caller-owned output span is too short; the required size is reported
  kUnreachable,      ///< the asset has no path between the two frames
  kNotAsset,         ///< the bytes do not carry the "CTEX" file identifier
  kNewerFormat,      ///< the asset's format version is newer than this runtime reads
  kMalformed,        ///< the bytes fail FlatBuffers verification (truncated, bad offsets)
  kCorrupt,          ///< the asset verifies as FlatBuffers but its contents are inconsistent
  kIoError,          ///< a file could not be opened, read or memory-mapped
  kOutOfMemory,      ///< an allocation at initialisation failed
  kNotReady,         ///< the object was not opened / initialised successfully
  /// The asset's format version is older than this runtime reads: `ctex-bake upgrade` rewrites
  /// it. New codes come last, so that the earlier ones keep their values (the C API's are the
  /// same numbers).
  kOlderFormat,
  /// The asset has no atlas to draw from (baked with --no-atlas, or upgraded without its source
  /// frames): rebake it, or upgrade it with the frames beside it.
  kNoAtlas,
};

/// A status code with a short human message. Trivially copyable; the message is a static string
/// (never null, never freed), e.g. "graph.neighbours: index out of range".
class Status {
 public:
  /// The OK status.
  constexpr Status() = default;
  /// A status with `code` and static `message` (must outlive the program; null becomes "").
  constexpr Status(StatusCode code, const char* message)
      : code_(code), message_(message ? message : "") {}

  constexpr bool IsOk() const { return code_ == StatusCode::kOk; }
  constexpr StatusCode Code() const { return code_; }
  /// One line, no trailing newline, never null.
  constexpr const char* Message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  const char* message_ = "ok";
};

/// A short name for `code`, e.g. "corrupt asset"; never null.
CTEX_API const char* StatusCodeName(StatusCode code);

}  // namespace ctex
