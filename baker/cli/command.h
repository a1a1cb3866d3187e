// SPDX-License-Identifier: MIT
// One ctex-bake command: its name, its usage text and what runs it. main.cpp dispatches over the
// table of all commands and builds the help from their texts, so the two cannot drift apart.
#pragma once

#include <span>

#include "cli_args.h"

namespace ctex::bake::cli {

/// A command of ctex-bake. `run` returns the exit code and throws UsageError (exit 2) or any
/// other exception (exit 1) with a one-line message.
struct Command {
  const char* name;
  /// The synopsis and a short description, each line indented by two spaces and ending with a
  /// newline, as the help prints it.
  const char* usage;
  int (*run)(Args& args);
};

/// Every command, in the order the help lists them.
std::span<const Command* const> Commands();

extern const Command kSynthCommand;
extern const Command kRenderCommand;
extern const Command kDistancesCommand;
extern const Command kBakeCommand;
extern const Command kInfoCommand;
extern const Command kUpgradeCommand;
extern const Command kPathCommand;
extern const Command kReportCommand;
extern const Command kRenderPathCommand;
extern const Command kExportCommand;

}  // namespace ctex::bake::cli
