#pragma once
// What a fuzz target does when an invariant breaks: print it and abort, so libFuzzer saves
// the input as a crash and the corpus replay test fails. Not assert(): NDEBUG builds keep it.
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                                  \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                       \
    }                                                                                     \
  } while (0)
