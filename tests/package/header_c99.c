/* SPDX-License-Identifier: MIT */
/* Compile-only: ctex.h as C99 with -Wall -Wextra -pedantic -Werror (tests/package/CMakeLists.txt),
 * the oldest C a binding generator or engine may parse it with. */
#include "ctex/ctex.h"

/* Something to compile, so the unit is not empty (pedantic C refuses an empty one). */
int ctex_header_c99_check(void);
int ctex_header_c99_check(void) {
  return (int)sizeof(ctex_sprite_state) + CTEX_OK;
}
