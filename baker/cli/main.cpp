// SPDX-License-Identifier: MIT
// ctex-bake: the baker's command line. It only parses, calls the libraries and prints; each
// command lives in its own <name>_command.cpp. Every failure becomes one line on stderr and a
// non-zero exit: 2 for a usage error, 1 for anything else.
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "command.h"
#include "ctex/version.h"
#include "options.h"
#include "render_command.h"

namespace ctex::bake::cli {

std::span<const Command* const> Commands() {
  static const Command* const kAll[] = {
      &kSynthCommand,   &kRenderCommand, &kDistancesCommand, &kBakeCommand,       &kInfoCommand,
      &kUpgradeCommand, &kPathCommand,   &kReportCommand,    &kRenderPathCommand, &kExportCommand,
  };
  return kAll;
}

namespace {

// The help: every command's own usage text, then the option sections they refer to.
std::string Usage() {
  std::string text = "usage: ctex-bake <command> [options]\n\ncommands:\n";
  for (const Command* command : Commands()) text += command->usage;
  text += "\n";
  text += kLoadOptionsUsage;
  text += kRenderOptionsUsage;
  text += kCommonOptionsUsage;
  return text;
}

int Main(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc);
  if (words.empty() || words[0] == "--help" || words[0] == "-h" || words[0] == "help") {
    std::fputs(Usage().c_str(), words.empty() ? stderr : stdout);
    return words.empty() ? 2 : 0;
  }
  if (words[0] == "--version") {
    std::printf("ctex-bake %s\n", VersionString());
    return 0;
  }
  const std::string name = words[0];
  for (const Command* command : Commands()) {
    if (name != command->name) continue;
    Args args(name, std::vector<std::string>(words.begin() + 1, words.end()));
    if (args.Flag("--help")) {
      std::fputs(Usage().c_str(), stdout);
      return 0;
    }
    return command->run(args);
  }
  throw UsageError("unknown command '" + name + "' (try ctex-bake --help)");
}

}  // namespace
}  // namespace ctex::bake::cli

int main(int argc, char** argv) {
  // Loading decodes thousands of frames, each through buffers of a few MB (ours and
  // OpenImageIO's). glibc serves those with mmap/munmap, and the page faults of fresh mappings
  // cost more than the decoding (measured 2x on 2000 frames). Keep them in the heap instead.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  try {
    return ctex::bake::cli::Main(argc, argv);
  } catch (const ctex::bake::cli::UsageError& e) {
    std::fprintf(stderr, "ctex-bake: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctex-bake: error: %s\n", e.what());
    return 1;
  }
}
