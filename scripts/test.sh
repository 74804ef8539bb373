#!/usr/bin/env bash
# Quick start, step 2: build and run the whole test suite through ctest
# (and, in the delimited block below, the Python package's with pytest).
#   scripts/test.sh              Release build in build/, then the Python package
#   scripts/test.sh --sanitize   AddressSanitizer + UBSan build in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
build_dir=${PLOTS_BUILD_DIR:-build}
options=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=${PLOTS_BUILD_DIR:-build-sanitize}
  # gcc, -O1 -g1: enough for ASan's reports (functions and lines), and less
  # than half the compile time of RelWithDebInfo on two cores. (A clang tree
  # shared with the fuzzers compiles once, but carries libFuzzer's coverage
  # counters into every test: the slowest test then passed its ctest
  # timeout on this machine.)
  options=(-DPLOTS_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DPLOTS_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi

cmake -S . -B "$build_dir" -G Ninja "${options[@]}" >/dev/null
# Everything: after scripts/run.sh built plots-run alone, the tests, the
# benchmarks and the other tools.
cmake --build "$build_dir" --parallel "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)"

# --- Python package: the wheel, and pytest in each virtual environment -----
# Not under --sanitize: an instrumented library cannot be loaded into the
# distribution's uninstrumented python3 without preloading the sanitizer
# runtime, whose leak report would then be CPython's own allocations.
if [ "${1:-}" != "--sanitize" ]; then
  bash scripts/setup_python.sh
  # One wheel, as `pip install .` builds it (pyproject.toml), with the build
  # tools setup_python.sh put in .venv; its build tree build/python-* is kept
  # between runs. Installed into .venv, and into .venv-sb3 (gymnasium 0.29
  # and Stable-Baselines3) when `scripts/setup_python.sh --with-sb3` made it.
  rm -rf build/wheels
  .venv/bin/python -m pip wheel --quiet --disable-pip-version-check --no-build-isolation --no-deps \
    --wheel-dir build/wheels .
  for venv in .venv .venv-sb3; do
    [ -x "$venv/bin/python" ] || continue
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps --force-reinstall \
      build/wheels/plots-*.whl
    # The pytest script, not `python -m pytest`, which would put the working
    # directory on sys.path: `import plots` must be the installed package.
    # The tests compare it with the tools of $build_dir.
    echo "+ $venv/bin/pytest python/tests"
    PLOTS_BUILD_DIR="$(cd "$build_dir" && pwd)" "$venv/bin/pytest" -q python/tests
  done
fi
# --- end Python package -----------------------------------------------------
