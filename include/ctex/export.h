// SPDX-License-Identifier: MIT
// CTEX_API marks what the runtime library exports. The shared library (libctex.so) is built with
// hidden visibility and CTEX_BUILDING_SHARED defined, so only the marked declarations (the C API
// and the runtime's public C++ classes and functions) are its ABI; the static library and code
// that includes the headers see an empty CTEX_API, or the default visibility to import.
#pragma once

#if defined(_WIN32)
#if defined(CTEX_BUILDING_SHARED)
#define CTEX_API __declspec(dllexport)
#elif defined(CTEX_USING_SHARED)
#define CTEX_API __declspec(dllimport)
#else
#define CTEX_API
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define CTEX_API __attribute__((visibility("default")))
#else
#define CTEX_API
#endif
