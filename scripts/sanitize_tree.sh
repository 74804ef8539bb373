# Sourced, not run: the one sanitizer build tree that `scripts/test.sh
# --sanitize` (the C++ test suite) and tests/fuzzing/run.sh (the libFuzzer
# harnesses) share, so that CI compiles the instrumented libraries once.
#
# clang, because libFuzzer is clang's; AddressSanitizer + UBSan in both.
# PLOTS_FUZZ adds libFuzzer's coverage instrumentation to everything (the
# tests run with it too: it only counts edges, and without libFuzzer's main
# the sanitizer runtime's no-op hooks receive the counts). Debug -O1 -g1:
# enough for ASan's reports (functions and lines), and less than half the
# compile time of RelWithDebInfo on two cores. No benchmarks: timing an
# instrumented build says nothing.
#
# Sets sanitize_build_dir (PLOTS_BUILD_DIR to change) and
# sanitize_cmake_options; both scripts configure with exactly these, so
# neither reconfigures the tree the other built.
sanitize_build_dir=${PLOTS_BUILD_DIR:-build-sanitize}
sanitize_cmake_options=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1"
                        -DPLOTS_SANITIZE=ON -DPLOTS_FUZZ=ON -DPLOTS_BUILD_TESTS=ON -DPLOTS_BUILD_BENCHMARKS=OFF)
if ! command -v clang++ >/dev/null; then
  echo "sanitize: clang++ not found; run scripts/setup.sh" >&2
  exit 2
fi

# A tree an older version of these scripts configured with gcc cannot switch
# compiler in place: start it afresh (its objects would all be rebuilt anyway).
if [ -f "$sanitize_build_dir/CMakeCache.txt" ] &&
   ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$sanitize_build_dir/CMakeCache.txt"; then
  echo "sanitize: $sanitize_build_dir was configured with another compiler; configuring it afresh with clang++"
  rm -rf "$sanitize_build_dir/CMakeCache.txt" "$sanitize_build_dir/CMakeFiles"
fi
