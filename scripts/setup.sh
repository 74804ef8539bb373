#!/usr/bin/env bash
# Installs the distribution packages plots builds against, skipping those
# already present, so it is safe to run again. Debian/Ubuntu (apt-get) only.
# The Python package's virtual environment is scripts/setup_python.sh's.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev catch2 libcli11-dev nlohmann-json3-dev
  libbox2d-dev libnlopt-cxx-dev libbenchmark-dev
  python3 python3-matplotlib
  # --- Python package: .venv and the headers its extension module builds with
  python3-venv python3-dev
  # --- end Python package
)

# --- fuzzing (tests/fuzzing/run.sh, .ci/run): clang and its compiler-rt,
# which holds libFuzzer and the sanitizer runtimes; the distribution's own.
packages+=(clang libclang-rt-dev)
# --- end fuzzing

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "setup: missing packages (${missing[*]}) and no apt-get on this machine;" \
       "install them with your package manager" >&2
  exit 2
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "setup: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
