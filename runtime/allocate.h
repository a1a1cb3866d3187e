// SPDX-License-Identifier: MIT
// The runtime's one allocation helper: it allocates only at initialisation (Asset::Open,
// Player::Init, BoundedPathSearch::Init) and reports a failure as a status, never by throwing.
#pragma once

#include <cstddef>
#include <memory>
#include <new>

namespace ctex::internal {

/// `count` default-initialised T, or null when the allocation fails (-fno-exceptions: no throw).
template <typename T>
std::unique_ptr<T[]> AllocateArray(std::size_t count) {
  return std::unique_ptr<T[]>(new (std::nothrow) T[count]);
}

/// A value-initialised T, or null when the allocation fails.
template <typename T>
std::unique_ptr<T> AllocateObject() {
  return std::unique_ptr<T>(new (std::nothrow) T());
}

}  // namespace ctex::internal
