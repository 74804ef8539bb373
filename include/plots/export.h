// PLOTS_API marks what libplots, libplots_continuous and libplots_testing
// export. The libraries are compiled with hidden symbols by default, so
// their public headers' classes and functions are the whole ABI, and their
// machinery (src/detail/, plots/internal/, each file's own helpers) can
// change without a user noticing. On ELF one attribute serves building and
// using a library alike; a static build needs none but keeps it harmlessly.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define PLOTS_API __attribute__((visibility("default")))
#else
#define PLOTS_API
#endif
