// SPDX-License-Identifier: MIT
// MappedFile and AssetFile built with CTEX_NO_MMAP (this test compiles runtime/mapped_file.cpp
// itself with it, ahead of the runtime library's mmap copy): the plain read a platform without
// mmap gets. The same asset must open and play as through the mmap build.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../runtime/test_assets.h"
#include "ctex/asset.h"
#include "ctex/path.h"

#if !defined(CTEX_NO_MMAP)
#error "this test checks the CTEX_NO_MMAP build of runtime/mapped_file.cpp"
#endif

namespace ctex {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path dir = fs::path(CTEX_TEST_TMP) / "mapped_file_fallback";
  fs::create_directories(dir);
  return dir;
}

void WriteFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::string AssetBytes() {
  return bake::BuildAssetBytes(test::RandomContents(7, {6, 5, 4}, 10));
}

TEST(MappedFileFallback, ReadsTheWholeFile) {
  const std::string bytes = AssetBytes();
  const fs::path path = TempDir() / "whole.ctex";
  WriteFile(path, bytes);
  MappedFile file;
  ASSERT_TRUE(file.Open(path.c_str()).IsOk());
  ASSERT_EQ(file.Bytes().size(), bytes.size());
  EXPECT_EQ(std::memcmp(file.Bytes().data(), bytes.data(), bytes.size()), 0);
  // An asset needs 4-byte aligned bytes; malloc gives at least that.
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(file.Bytes().data()) % 4, 0u);
}

TEST(MappedFileFallback, OwnsACopy) {
  // A read copy keeps its bytes when the file changes under it (a MAP_PRIVATE mapping on Linux
  // shows the file's new contents until a page is written): this is what proves the fallback is
  // the code under test.
  const std::string bytes = AssetBytes();
  const fs::path path = TempDir() / "copy.ctex";
  WriteFile(path, bytes);
  MappedFile file;
  ASSERT_TRUE(file.Open(path.c_str()).IsOk());
  {
    std::fstream io(path, std::ios::binary | std::ios::in | std::ios::out);
    const std::string zeros(bytes.size(), '\0');
    io.write(zeros.data(), std::streamsize(zeros.size()));
    ASSERT_TRUE(io.good());
  }
  ASSERT_EQ(file.Bytes().size(), bytes.size());
  EXPECT_EQ(std::memcmp(file.Bytes().data(), bytes.data(), bytes.size()), 0);
}

TEST(MappedFileFallback, EmptyMissingAndDirectory) {
  const fs::path dir = TempDir();
  const fs::path empty = dir / "empty.ctex";
  WriteFile(empty, "");
  MappedFile file;
  EXPECT_TRUE(file.Open(empty.c_str()).IsOk());
  EXPECT_TRUE(file.Bytes().empty());
  EXPECT_EQ(file.Open((dir / "missing.ctex").c_str()).Code(), StatusCode::kIoError);
  EXPECT_TRUE(file.Bytes().empty());
  EXPECT_EQ(file.Open(dir.c_str()).Code(), StatusCode::kIoError);
  EXPECT_TRUE(file.Bytes().empty());
  EXPECT_EQ(file.Open(nullptr).Code(), StatusCode::kInvalidArgument);
}

TEST(MappedFileFallback, MovesAndReopens) {
  const std::string bytes = AssetBytes();
  const fs::path path = TempDir() / "move.ctex";
  WriteFile(path, bytes);
  MappedFile a;
  ASSERT_TRUE(a.Open(path.c_str()).IsOk());
  ASSERT_TRUE(a.Open(path.c_str()).IsOk());  // the first copy is freed (LeakSanitizer checks)
  MappedFile b(std::move(a));
  EXPECT_TRUE(a.Bytes().empty());
  ASSERT_EQ(b.Bytes().size(), bytes.size());
  MappedFile c;
  c = std::move(b);
  EXPECT_TRUE(b.Bytes().empty());
  EXPECT_EQ(std::memcmp(c.Bytes().data(), bytes.data(), bytes.size()), 0);
}

TEST(MappedFileFallback, AssetFileOpensAndFindsPaths) {
  const bake::AssetContents contents = test::RandomContents(11, {8, 6, 5}, 12);
  const fs::path path = TempDir() / "asset.ctex";
  WriteFile(path, bake::BuildAssetBytes(contents));
  AssetFile file;
  ASSERT_TRUE(file.Open(path.c_str(), Verification::kFull).IsOk());
  const Asset& asset = file.Get();
  ASSERT_EQ(asset.FrameCount(), 19);
  // The same paths as the asset opened from the bytes in memory.
  const test::Bytes memory(bake::BuildAssetBytes(contents));
  Asset reference;
  ASSERT_TRUE(reference.Open(memory.span(), Verification::kFull).IsOk());
  std::vector<int> path_a(std::size_t(asset.MaxPathFrames())), path_b(path_a.size());
  for (int from = 0; from < asset.FrameCount(); ++from) {
    for (int to = 0; to < asset.FrameCount(); ++to) {
      int count_a = 0, count_b = 0;
      const Status a = FindPath(asset, from, to, path_a, &count_a);
      const Status b = FindPath(reference, from, to, path_b, &count_b);
      ASSERT_EQ(a.Code(), b.Code()) << from << " -> " << to;
      ASSERT_EQ(count_a, count_b) << from << " -> " << to;
      for (int i = 0; i < count_a; ++i) ASSERT_EQ(path_a[std::size_t(i)], path_b[std::size_t(i)]);
    }
  }
  file.Close();
  EXPECT_FALSE(file.Get().IsOpen());
  // A file that is not an asset is refused by Asset::Open after the read.
  const fs::path junk = TempDir() / "junk.ctex";
  WriteFile(junk, std::string(64, 'x'));
  EXPECT_EQ(file.Open(junk.c_str()).Code(), StatusCode::kNotAsset);
}

}  // namespace
}  // namespace ctex
