// SPDX-License-Identifier: MIT
// Reading assets of every format for `ctex-bake upgrade` (asset_upgrade.h), on the golden files
// of tests/golden: each older format reads and what it upgrades to is a current asset the runtime
// verifies; upgrading is idempotent; a file that is no asset is refused naming it.
#include "ctex/bake/asset_upgrade.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

// The golden files sit next to this file's directory, so no build setting is needed to find them.
std::string GoldenPath(int format) {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "golden" /
          ("sprite_v" + std::to_string(format) + ".ctex"))
      .string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The status the runtime gives `bytes` at full verification.
Status OpenFully(const std::string& bytes) {
  std::vector<std::uint32_t> aligned((bytes.size() + 3) / 4);
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(aligned.data()));
  Asset asset;
  return asset.Open(aligned.data(), bytes.size(), Verification::kFull);
}

// The message of the Error ReadAssetForUpgrade throws for `path`, or "" when it reads.
std::string UpgradeError(const std::string& path) {
  try {
    ReadAssetForUpgrade(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(AssetUpgrade, EveryGoldenFormatUpgradesToAVerifiedCurrentAsset) {
  static_assert(kFormatVersion == 6, "a new format adds its golden file here");
  for (std::uint32_t format = 1; format <= kFormatVersion; ++format) {
    SCOPED_TRACE("format " + std::to_string(format));
    const AssetContents read = ReadAssetForUpgrade(GoldenPath(int(format)));
    EXPECT_EQ(read.format_version, format);
    // tests/golden/README.md: 48 frames of the synthetic set in 4 clips.
    EXPECT_EQ(read.frames.size(), 48u);
    EXPECT_EQ(read.clips.size(), 4u);
    EXPECT_NO_THROW(read.Validate());
    const std::string upgraded = BuildAssetBytes(read);
    const Status status = OpenFully(upgraded);
    EXPECT_TRUE(status.IsOk()) << status.Message();
    const AssetContents back = ParseAssetBytes(upgraded, "upgraded");
    EXPECT_EQ(back.format_version, kFormatVersion);
    EXPECT_EQ(back.frames.size(), read.frames.size());
    EXPECT_EQ(back.neighbours, read.neighbours);
    EXPECT_EQ(back.first_moves.runs, read.first_moves.runs);
  }
}

TEST(AssetUpgrade, UpgradingIsIdempotent) {
  const std::string dir = test::ScratchDir("asset_upgrade_idempotent");
  for (int format = 1; format <= int(kFormatVersion); ++format) {
    SCOPED_TRACE("format " + std::to_string(format));
    const std::string once = BuildAssetBytes(ReadAssetForUpgrade(GoldenPath(format)));
    const std::string path = dir + "/v" + std::to_string(format) + ".ctex";
    test::WriteBytes(path, once);
    // An upgraded file is a current one: it reads as ReadAsset reads it and rewrites unchanged.
    const AssetContents again = ReadAssetForUpgrade(path);
    EXPECT_EQ(again.format_version, kFormatVersion);
    EXPECT_EQ(BuildAssetBytes(again), once);
    EXPECT_EQ(BuildAssetBytes(ReadAsset(path)), once);
  }
  // The current golden file reads exactly as ReadAsset reads it.
  EXPECT_EQ(BuildAssetBytes(ReadAssetForUpgrade(GoldenPath(6))),
            BuildAssetBytes(ReadAsset(GoldenPath(6))));
}

TEST(AssetUpgrade, WhatIsNoAssetIsRefusedNamingTheFile) {
  const std::string dir = test::ScratchDir("asset_upgrade_refused");
  std::vector<std::string> paths = {dir + "/missing.ctex"};
  test::WriteBytes(dir + "/empty.ctex", "");
  test::WriteBytes(dir + "/text.ctex", "this is not an asset, only some text of about 60 bytes.");
  paths.push_back(dir + "/empty.ctex");
  paths.push_back(dir + "/text.ctex");
  // Each golden format cut in half, and with its second half zeroed.
  for (int format = 1; format <= int(kFormatVersion); ++format) {
    const std::string bytes = ReadBytes(GoldenPath(format));
    ASSERT_FALSE(bytes.empty());
    const std::string cut = dir + "/cut_v" + std::to_string(format) + ".ctex";
    test::WriteBytes(cut, bytes.substr(0, bytes.size() / 2));
    paths.push_back(cut);
    std::string zeroed = bytes;
    std::fill(zeroed.begin() + std::ptrdiff_t(zeroed.size() / 2), zeroed.end(), '\0');
    const std::string zero = dir + "/zeroed_v" + std::to_string(format) + ".ctex";
    test::WriteBytes(zero, zeroed);
    paths.push_back(zero);
  }
  for (const std::string& path : paths) {
    const std::string message = UpgradeError(path);
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << path << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ctex::bake
