// SPDX-License-Identifier: MIT
#include "ctex/version.h"

namespace ctex {

// CTEX_VERSION_STRING comes from the build (PROJECT_VERSION in the top CMakeLists.txt).
#ifndef CTEX_VERSION_STRING
#error "CTEX_VERSION_STRING must be defined by the build"
#endif

const char* VersionString() {
  return CTEX_VERSION_STRING;
}

}  // namespace ctex
