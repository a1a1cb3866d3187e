// SPDX-License-Identifier: MIT
// A plain main for the fuzz target: feeds files through LLVMFuzzerTestOneInput without libFuzzer,
// so asset_fuzz.cpp builds with any compiler and ctest replays the seed corpus (and, given a crash
// file, reproduces it under a debugger or the sanitizer build).
//
// Usage: asset_fuzz_replay PATH...
// Each PATH is a file or a directory, searched recursively; a directory's files run in sorted
// order so a run is reproducible. Each file's name is printed before it runs, so the last name
// printed before an abort is the culprit. Exits 0 once every file ran, 2 when a path cannot be
// read or no file was found (an empty or missing corpus must not pass silently); a broken runtime
// contract aborts inside the target.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// Appends the regular files at or under `path`; false (with a message) when it cannot be listed.
bool Collect(const fs::path& path, std::vector<fs::path>* files) {
  std::error_code error;
  if (fs::is_regular_file(path, error)) {
    files->push_back(path);
    return true;
  }
  if (!fs::is_directory(path, error)) {
    std::fprintf(stderr, "asset_fuzz_replay: %s: not a file or directory\n", path.c_str());
    return false;
  }
  std::vector<fs::path> found;
  for (fs::recursive_directory_iterator it(path, error), end; !error && it != end;
       it.increment(error)) {
    if (it->is_regular_file(error)) found.push_back(it->path());
  }
  if (error) {
    std::fprintf(stderr, "asset_fuzz_replay: %s: %s\n", path.c_str(), error.message().c_str());
    return false;
  }
  std::sort(found.begin(), found.end());
  files->insert(files->end(), found.begin(), found.end());
  return true;
}

bool Read(const fs::path& path, std::vector<std::uint8_t>* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE_OR_DIRECTORY...\n", argv[0]);
    return 2;
  }
  std::vector<fs::path> files;
  bool ok = true;
  for (int i = 1; i < argc; ++i) ok = Collect(argv[i], &files) && ok;
  if (!ok) return 2;
  if (files.empty()) {
    std::fprintf(stderr, "asset_fuzz_replay: no input files found\n");
    return 2;
  }

  std::vector<std::uint8_t> bytes;
  std::size_t total = 0;
  for (const fs::path& file : files) {
    if (!Read(file, &bytes)) {
      std::fprintf(stderr, "asset_fuzz_replay: %s: cannot read\n", file.c_str());
      return 2;
    }
    std::printf("%s (%zu bytes)\n", file.c_str(), bytes.size());
    std::fflush(stdout);
    // data() of an empty vector may be null; libFuzzer passes a valid pointer for size 0 too.
    const std::uint8_t empty = 0;
    LLVMFuzzerTestOneInput(bytes.empty() ? &empty : bytes.data(), bytes.size());
    total += bytes.size();
  }
  std::printf("asset_fuzz_replay: %zu inputs, %zu bytes, no contract broken\n", files.size(),
              total);
  return 0;
}
