// SPDX-License-Identifier: MIT
#pragma once

#include "ctex/export.h"

namespace ctex {

/// The library version as "MAJOR.MINOR.PATCH"; a static string, never null.
CTEX_API const char* VersionString();

}  // namespace ctex
