// SPDX-License-Identifier: MIT
// The .npy reader and writer (npy.h): what WriteNpy writes is the NumPy format 1.0 byte for byte
// (magic, little-endian header length, a header padded to a multiple of 64 bytes and ended by a
// newline, C-order float32 data), ReadNpy reads it and NumPy's other float layouts back, and
// every file it cannot read is refused naming the file.
#include "ctex/bake/npy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "ctex/bake/error.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

// A folder of this test's own (ctest runs tests in parallel processes).
std::string Dir() {
  return test::ScratchDir(std::string("npy_") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A format 1.0 .npy file with `header` (padded as NumPy pads it) and `data`.
std::string NpyBytes(std::string header, const std::string& data) {
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  bytes += char(header.size() & 0xff);
  bytes += char(header.size() >> 8);
  return bytes + header + data;
}

template <typename T>
std::string Raw(std::initializer_list<T> values, bool big_endian = false) {
  std::string out;
  for (T v : values) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
  }
  return out;
}

// The message of the Error ReadNpy throws for `path`, or "" when it reads.
std::string ReadError(const std::string& path) {
  try {
    ReadNpy(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Npy, WritesFormatOneWithAPaddedHeaderAndCOrderFloats) {
  const std::string path = Dir() + "/m.npy";
  Eigen::MatrixXf m(2, 3);
  m << 1, 2, 3, 4, 5, 6.5f;
  WriteNpy(path, m);
  const std::string bytes = ReadBytes(path);
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t header_length =
      std::uint8_t(bytes[8]) | (std::size_t(std::uint8_t(bytes[9])) << 8);
  const std::size_t data_start = 10 + header_length;
  EXPECT_EQ(data_start % 64, 0u);  // the data starts 64-byte aligned
  const std::string header = bytes.substr(10, header_length);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 0), 0u)
      << header;
  EXPECT_EQ(header.find_first_not_of(' ', header.find('}') + 1), header.size() - 1);
  // Row by row, little-endian float32, nothing after.
  EXPECT_EQ(bytes.substr(data_start), Raw<float>({1, 2, 3, 4, 5, 6.5f}));
}

TEST(Npy, FloatMatricesRoundTripExactly) {
  const std::string dir = Dir();
  Eigen::MatrixXf m(3, 4);
  m << 0.1f, -0.0f, 1e-38f, std::numeric_limits<float>::denorm_min(), 3e38f, -7, 1.0f / 3.0f, 42,
      std::numeric_limits<float>::infinity(), 2, 3, 4;
  WriteNpy(dir + "/m.npy", m);
  const Eigen::MatrixXf back = ReadNpy(dir + "/m.npy");
  ASSERT_EQ(back.rows(), 3);
  ASSERT_EQ(back.cols(), 4);
  EXPECT_EQ(std::memcmp(back.data(), m.data(), sizeof(float) * 12), 0) << back;
  // Shapes of every header length around a 64-byte boundary, and a one-entry matrix.
  for (const auto& [rows, cols] : {std::pair{1, 1}, std::pair{1, 100}, std::pair{100, 1},
                                   std::pair{17, 1000}, std::pair{123, 45}}) {
    const Eigen::MatrixXf r = Eigen::MatrixXf::Random(rows, cols);
    WriteNpy(dir + "/r.npy", r);
    const std::string bytes = ReadBytes(dir + "/r.npy");
    EXPECT_EQ((10 + std::uint8_t(bytes[8]) + (std::size_t(std::uint8_t(bytes[9])) << 8)) % 64, 0u);
    EXPECT_EQ(ReadNpy(dir + "/r.npy"), r) << rows << " x " << cols;
  }
}

TEST(Npy, ReadsDoublesFortranOrderAndBigEndian) {
  const std::string dir = Dir();
  Eigen::MatrixXf expected(2, 3);
  expected << 1, 2, 3, 4, 5, 6;
  test::WriteBytes(dir + "/f8.npy",
                   NpyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }",
                            Raw<double>({1, 2, 3, 4, 5, 6})));
  EXPECT_EQ(ReadNpy(dir + "/f8.npy"), expected);
  // Column by column.
  test::WriteBytes(dir + "/fortran.npy",
                   NpyBytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }",
                            Raw<float>({1, 4, 2, 5, 3, 6})));
  EXPECT_EQ(ReadNpy(dir + "/fortran.npy"), expected);
  test::WriteBytes(dir + "/big.npy",
                   NpyBytes("{'descr': '>f8', 'fortran_order': False, 'shape': (2, 3), }",
                            Raw<double>({1, 2, 3, 4, 5, 6}, true)));
  EXPECT_EQ(ReadNpy(dir + "/big.npy"), expected);
  // A double that is no float is rounded to the nearest.
  test::WriteBytes(dir + "/third.npy",
                   NpyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1), }",
                            Raw<double>({1.0 / 3.0})));
  EXPECT_EQ(ReadNpy(dir + "/third.npy")(0, 0), 1.0f / 3.0f);
}

TEST(Npy, RefusesWhatItCannotReadNamingTheFile) {
  const std::string dir = Dir();
  const std::string good_data = Raw<float>({1, 2, 3, 4});
  struct Case {
    const char* name;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"empty.npy", "", "not a NumPy .npy file (bad magic)"},
      {"magic.npy", "\x93NUMPX\x01\x00\x00\x00", "not a NumPy .npy file (bad magic)"},
      {"version.npy", std::string("\x93NUMPY\x04\x00\x00\x00", 10),
       "unsupported .npy format version 4"},
      {"cut_header.npy", NpyBytes("{'descr': '<f4', 'shape': (2, 2), }", "").substr(0, 40),
       "truncated .npy header"},
      {"no_dtype.npy", NpyBytes("{'fortran_order': False, 'shape': (2, 2), }", good_data),
       "has no dtype ('descr')"},
      {"int.npy",
       NpyBytes("{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }", good_data),
       "dtype 'descr': '<i4' is not float32 or float64"},
      {"half.npy",
       NpyBytes("{'descr': '<f2', 'fortran_order': False, 'shape': (2, 2), }", good_data),
       "is not float32 or float64"},
      {"rank1.npy",
       NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", good_data),
       "not 2-dimensional"},
      {"rank3.npy",
       NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 2), }", good_data),
       "not 2-dimensional"},
      {"empty_shape.npy",
       NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 2), }", ""),
       "shape (0, 2) is empty or too large"},
      {"cut_data.npy",
       NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }",
                good_data.substr(0, 15)),
       "data is truncated (15 bytes for 16)"},
  };
  for (const Case& c : cases) {
    const std::string path = dir + "/" + c.name;
    test::WriteBytes(path, c.bytes);
    const std::string message = ReadError(path);
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.message), std::string::npos) << c.name << ": " << message;
  }
  EXPECT_EQ(ReadError(dir + "/missing.npy"), dir + "/missing.npy: cannot open .npy file");
}

TEST(Npy, WriteFailureNamesThePath) {
  const std::string path = Dir();  // a folder
  try {
    WriteNpy(path, Eigen::MatrixXf::Ones(2, 2));
    ADD_FAILURE() << "wrote over a folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctex::bake
