// SPDX-License-Identifier: MIT
// Small text formatters the commands share: JSON and CSV fields, byte counts.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ctex/bake/json.h"

namespace ctex::bake::cli {

/// `values` as a JSON array of JsonNumber (ctex/bake/json.h, with JsonString).
std::string JsonArray(const std::vector<float>& values);
/// `text` as one CSV field: quoted (with "" for ") when it holds a comma, quote or newline.
std::string CsvField(const std::string& text);
/// A byte count for a person: "812 B", "3.4 KiB", "1.25 MiB".
std::string FormatBytes(std::size_t bytes);

}  // namespace ctex::bake::cli
