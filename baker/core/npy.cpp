// SPDX-License-Identifier: MIT
#include "ctex/bake/npy.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <regex>
#include <vector>

#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/image.h"

namespace ctex::bake {

static_assert(std::endian::native == std::endian::little, "the .npy writer assumes little-endian");

void WriteNpy(const std::string& path, const Eigen::MatrixXf& matrix) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(matrix.rows()) + ", " + std::to_string(matrix.cols()) +
                       "), }";
  // Magic (6) + version (2) + header length (2) + header, padded with spaces to a multiple of 64
  // and ended by a newline, as the format requires.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes.push_back(char(1));
  bytes.push_back(char(0));
  bytes.push_back(char(header.size() & 0xff));
  bytes.push_back(char((header.size() >> 8) & 0xff));
  bytes += header;
  const std::size_t data_offset = bytes.size();
  bytes.resize(data_offset + sizeof(float) * matrix.size());
  // C order: row by row.
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = matrix;
  std::memcpy(bytes.data() + data_offset, rows.data(), sizeof(float) * rows.size());
  WriteFileAtomically(path, bytes);
}

Eigen::MatrixXf ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open .npy file");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) {
    throw Error(path + ": not a NumPy .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_length = 0, header_start = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) |
                    (std::size_t(static_cast<unsigned char>(bytes[9])) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw Error(path + ": truncated .npy header");
    for (int i = 0; i < 4; ++i) {
      header_length |= std::size_t(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    }
    header_start = 12;
  } else {
    throw Error(path + ": unsupported .npy format version " + std::to_string(major));
  }
  if (header_start + header_length > bytes.size()) throw Error(path + ": truncated .npy header");
  const std::string header(bytes.data() + header_start, header_length);
  std::smatch match;
  if (!std::regex_search(header, match, std::regex(R"('descr'\s*:\s*'([<>|=])([fi])(\d+)')"))) {
    throw Error(path + ": .npy header has no dtype ('descr')");
  }
  const char order = match[1].str()[0];
  const char kind = match[2].str()[0];
  const int size = std::stoi(match[3].str());
  if (kind != 'f' || (size != 4 && size != 8)) {
    throw Error(path + ": dtype " + match[0].str() + " is not float32 or float64");
  }
  const bool swap = order == '>';
  const bool fortran = std::regex_search(header, std::regex(R"('fortran_order'\s*:\s*True)"));
  if (!std::regex_search(header, match,
                         std::regex(R"('shape'\s*:\s*\(\s*(\d+)\s*,\s*(\d+)\s*,?\s*\))"))) {
    throw Error(path + ": .npy array is not 2-dimensional (shape must be (rows, cols))");
  }
  const long long rows = std::stoll(match[1].str()), cols = std::stoll(match[2].str());
  if (rows <= 0 || cols <= 0 || rows > 1000000 || cols > 1000000) {
    throw Error(path + ": .npy shape (" + match[1].str() + ", " + match[2].str() +
                ") is empty or too large");
  }
  const std::size_t data_start = header_start + header_length;
  const std::size_t needed = std::size_t(rows) * std::size_t(cols) * std::size_t(size);
  if (bytes.size() - data_start < needed) {
    throw Error(path + ": .npy data is truncated (" + std::to_string(bytes.size() - data_start) +
                " bytes for " + std::to_string(needed) + ")");
  }
  Eigen::MatrixXf matrix(rows, cols);
  const char* data = bytes.data() + data_start;
  for (long long r = 0; r < rows; ++r) {
    for (long long c = 0; c < cols; ++c) {
      const std::size_t index = fortran ? std::size_t(c) * rows + r : std::size_t(r) * cols + c;
      std::array<char, 8> raw{};
      std::memcpy(raw.data(), data + index * size, size);
      if (swap) {
        for (int b = 0; b < size / 2; ++b) std::swap(raw[b], raw[size - 1 - b]);
      }
      if (size == 4) {
        float value;
        std::memcpy(&value, raw.data(), 4);
        matrix(r, c) = value;
      } else {
        double value;
        std::memcpy(&value, raw.data(), 8);
        matrix(r, c) = float(value);
      }
    }
  }
  return matrix;
}

void HeatMapColour(float t, std::uint8_t rgb[3]) {
  // A perceptually ordered ramp (black, purple, red-orange, light yellow), like magma.
  static const float kStops[5][3] = {
      {0, 0, 4}, {80, 18, 123}, {183, 55, 121}, {251, 135, 97}, {252, 253, 191}};
  const float scaled = (std::isnan(t) ? 0.0f : std::clamp(t, 0.0f, 1.0f)) * 4.0f;
  const int k = std::min(3, int(scaled));
  const float f = scaled - float(k);
  for (int c = 0; c < 3; ++c) {
    rgb[c] = std::uint8_t(std::lround(kStops[k][c] + f * (kStops[k + 1][c] - kStops[k][c])));
  }
}

RgbaImage HeatMapImage(const Eigen::MatrixXf& matrix) {
  if (matrix.size() == 0) throw Error("cannot draw a heat map of an empty matrix");
  float top = 0.0f;
  for (Eigen::Index i = 0; i < matrix.size(); ++i) {
    if (std::isfinite(matrix.data()[i])) top = std::max(top, matrix.data()[i]);
  }
  if (top <= 0.0f) top = 1.0f;
  const int factor =
      std::max<int>(1, int(512 / std::max<Eigen::Index>(matrix.rows(), matrix.cols())));
  RgbaImage image(int(matrix.cols() * factor), int(matrix.rows() * factor));
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float value = matrix(y / factor, x / factor);
      std::uint8_t* px = image.At(x, y);
      px[3] = 255;
      if (!std::isfinite(value)) {
        px[0] = 0, px[1] = 200, px[2] = 0;  // non-finite entries stand out in green
        continue;
      }
      HeatMapColour(value / top, px);
    }
  }
  return image;
}

void WriteHeatMap(const std::string& path, const Eigen::MatrixXf& matrix) {
  if (matrix.size() == 0) throw Error(path + ": cannot draw a heat map of an empty matrix");
  WriteImage(path, HeatMapImage(matrix));
}

}  // namespace ctex::bake
