#pragma once
// Programmer errors: a failed PGDVIO_ASSERT prints file:line and aborts, in every build type.
// Bad data is never asserted on; it is reported through status values and counters.
#include <cstdio>
#include <cstdlib>

#define PGDVIO_ASSERT(cond)                                                                 \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "%s:%d: assertion failed: %s\n", __FILE__, __LINE__, #cond);     \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)
