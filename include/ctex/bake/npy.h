// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "ctex/bake/image.h"

namespace ctex::bake {

/// Writes `matrix` as a NumPy .npy file (format 1.0, little-endian float32 '<f4', C order, shape
/// (rows, cols)), via a temporary file renamed into place. Throws Error naming `path` on failure.
void WriteNpy(const std::string& path, const Eigen::MatrixXf& matrix);

/// Reads a 2-D .npy file of float32 or float64 (either byte order, C or Fortran order) into a
/// float matrix. Throws Error naming `path` and the problem for anything else: not an .npy file,
/// an unsupported dtype or rank, a truncated data section.
Eigen::MatrixXf ReadNpy(const std::string& path);

/// The heat-map colour of t in [0, 1] (clamped): black through purple and orange to light yellow,
/// a perceptually ordered ramp like magma. Writes 3 bytes of RGB.
void HeatMapColour(float t, std::uint8_t rgb[3]);

/// `matrix` as a heat-map image, one pixel per entry (up-scaled by an integer factor when small,
/// so tiny matrices stay visible): 0 to the largest finite value along HeatMapColour; non-finite
/// entries green. Throws Error for an empty matrix.
RgbaImage HeatMapImage(const Eigen::MatrixXf& matrix);

/// Writes `matrix` as a heat-map PNG, one pixel per entry (up-scaled by an integer factor when
/// small, so tiny matrices stay visible): 0 black through purple and orange to the largest finite
/// value in light yellow, as the paper's Figure 3 reads (dark = similar). Throws Error on failure.
void WriteHeatMap(const std::string& path, const Eigen::MatrixXf& matrix);

}  // namespace ctex::bake
