// SPDX-License-Identifier: MIT
#include "ctex/bake/file_util.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace fs = std::filesystem;

namespace {

// A name no concurrent writer in this or another process will pick: pid plus a counter.
std::string TemporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here.
  std::string name(1, '.');
  name += target.stem().string();
  name += ".partial-";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter++);
  name += target.extension().string();
  return (target.parent_path() / name).string();
}

}  // namespace

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write) {
  const fs::path target = fs::absolute(fs::path(path));
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) {
    throw Error(target.parent_path().string() + ": cannot create directory: " + ec.message());
  }
  if (fs::is_directory(target, ec)) throw Error(path + ": is a directory, expected a file path");
  const std::string temporary = TemporaryPathFor(target);
  try {
    write(temporary);
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw Error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot open for writing");
    out.write(contents.data(), std::streamsize(contents.size()));
    out.close();
    if (!out) throw Error(path + ": write failed (disk full?)");
  });
}

}  // namespace ctex::bake
