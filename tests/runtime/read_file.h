/* SPDX-License-Identifier: MIT */
/* The C test programs' file reader (tests/runtime/c_api_test.c, tests/web/script_native.c). */
#ifndef CTEX_TESTS_READ_FILE_H_
#define CTEX_TESTS_READ_FILE_H_

#include <stdio.h>
#include <stdlib.h>

/* The whole file at `path` in one malloc'd block (at least 1 byte, so an empty file reads too;
 * malloc's alignment covers the 4 bytes ctex_asset_open needs), its size in `*size`; NULL when
 * it cannot be read. */
static unsigned char* ReadFile(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  if (n < 0) {
    fclose(f);
    return NULL;
  }
  unsigned char* bytes = (unsigned char*)malloc(n > 0 ? (size_t)n : 1);
  if (bytes && n > 0 && fread(bytes, 1, (size_t)n, f) != (size_t)n) {
    free(bytes);
    bytes = NULL;
  }
  fclose(f);
  *size = (size_t)n;
  return bytes;
}

#endif /* CTEX_TESTS_READ_FILE_H_ */
