// SPDX-License-Identifier: MIT
// Image files written by WriteImage and read back by ReadRgba (image.h): one alpha rule for every
// layout, and the errors that name the file.
#include "ctex/bake/image.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include "ctex/bake/error.h"
#include "png_writer.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

// A small image where every pixel differs: colours from the position, alpha from 0 to 255.
RgbaImage Gradient(int width, int height) {
  RgbaImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.At(x, y);
      p[0] = std::uint8_t(x * 17);
      p[1] = std::uint8_t(y * 29);
      p[2] = std::uint8_t((x + y) * 7);
      p[3] = std::uint8_t((y * width + x) * 255 / (width * height - 1));
    }
  }
  return image;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadRgba(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(ImageTest, RgbaRoundTripKeepsStraightAlpha) {
  const std::string dir = test::ScratchDir("image_rgba");
  const RgbaImage image = Gradient(9, 7);
  WriteImage(dir + "/rgba.png", image);
  const RgbaImage read = ReadRgba(dir + "/rgba.png");
  EXPECT_EQ(read.width, 9);
  EXPECT_EQ(read.height, 7);
  // Colours under alpha 0 and partial alpha come back as written: nothing premultiplied.
  EXPECT_EQ(read.pixels, image.pixels);
}

TEST(ImageTest, RgbWithoutAlphaReadsOpaque) {
  const std::string dir = test::ScratchDir("image_rgb");
  const RgbaImage image = Gradient(6, 5);
  WriteImage(dir + "/rgb.png", image, /*with_alpha=*/false);
  const RgbaImage read = ReadRgba(dir + "/rgb.png");
  ASSERT_EQ(read.pixels.size(), image.pixels.size());
  for (std::size_t p = 0; p < image.pixels.size(); p += 4) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(read.pixels[p + c], image.pixels[p + c]) << p;
    EXPECT_EQ(read.pixels[p + 3], 255) << p;
  }
}

TEST(ImageTest, GreyIsReplicatedAndOpaque) {
  const std::string dir = test::ScratchDir("image_grey");
  GrayImage grey(4, 3);
  for (std::size_t p = 0; p < grey.pixels.size(); ++p) grey.pixels[p] = float(p) / 11.0f;
  WriteImage(dir + "/grey.png", grey);
  const RgbaImage read = ReadRgba(dir + "/grey.png");
  ASSERT_EQ(read.width, 4);
  ASSERT_EQ(read.height, 3);
  for (std::size_t p = 0; p < grey.pixels.size(); ++p) {
    const std::uint8_t* px = &read.pixels[p * 4];
    const int expected = int(std::lround(grey.pixels[p] * 255.0f));
    EXPECT_EQ(px[0], expected) << p;
    EXPECT_EQ(px[1], expected) << p;
    EXPECT_EQ(px[2], expected) << p;
    EXPECT_EQ(px[3], 255) << p;
  }
}

TEST(ImageTest, GreyWithAlphaKeepsItsAlpha) {
  const std::string dir = test::ScratchDir("image_grey_alpha");
  const RgbaImage image = Gradient(5, 4);
  const test::png::Image png = test::png::FromRgba(image, test::png::ColourType::kGreyAlpha);
  test::WriteBytes(dir + "/ga.png", test::png::Encode(png));
  const RgbaImage read = ReadRgba(dir + "/ga.png");
  ASSERT_EQ(read.pixels.size(), image.pixels.size());
  for (std::size_t p = 0; p < png.samples.size() / 2; ++p) {
    const std::uint8_t* px = &read.pixels[p * 4];
    EXPECT_EQ(px[0], png.samples[p * 2]) << p;
    EXPECT_EQ(px[1], png.samples[p * 2]) << p;
    EXPECT_EQ(px[2], png.samples[p * 2]) << p;
    EXPECT_EQ(px[3], image.pixels[p * 4 + 3]) << p;
  }
}

TEST(ImageTest, BytesReadAsTheFileDoes) {
  const std::string dir = test::ScratchDir("image_bytes");
  const RgbaImage image = Gradient(8, 8);
  WriteImage(dir + "/page.png", image);
  EXPECT_EQ(ReadRgbaFromBytes(ReadAll(dir + "/page.png"), "page").pixels, image.pixels);
}

TEST(ImageTest, TruncatedPngIsRefusedNamingTheFile) {
  const std::string dir = test::ScratchDir("image_truncated");
  WriteImage(dir + "/whole.png", Gradient(16, 16));
  const std::string bytes = ReadAll(dir + "/whole.png");
  test::WriteBytes(dir + "/half.png", bytes.substr(0, bytes.size() / 2));
  const std::string message = ErrorOf(dir + "/half.png");
  EXPECT_NE(message.find(dir + "/half.png"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated or damaged PNG"), std::string::npos) << message;
  try {
    ReadRgbaFromBytes(bytes.substr(0, bytes.size() - 1), "embedded page");
    ADD_FAILURE() << "a PNG without its last byte was read";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("embedded page: truncated"), std::string::npos)
        << error.what();
  }
}

TEST(ImageTest, MissingFileIsAnErrorNamingIt) {
  const std::string dir = test::ScratchDir("image_missing");
  const std::string message = ErrorOf(dir + "/absent.png");
  EXPECT_EQ(message.rfind(dir + "/absent.png: cannot read image", 0), 0u) << message;
}

}  // namespace
}  // namespace ctex::bake
