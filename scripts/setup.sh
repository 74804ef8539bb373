#!/usr/bin/env bash
# Installs the distribution packages plots builds against, skipping those
# already present, then the Python virtual environment .venv at the
# repository root (from the distribution's python3) with what the Python
# package builds and tests with: nanobind, scikit-build-core, gymnasium,
# pytest. Safe to run again. Debian/Ubuntu (apt-get) only.
#   scripts/setup.sh                  distribution packages and .venv
#   scripts/setup.sh --python-extras  also dask's distributed (plots.bench on a cluster)
set -euo pipefail
cd "$(dirname "$0")/.."

python_extras=false
if [ "${1:-}" = "--python-extras" ]; then python_extras=true; fi

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev catch2 libcli11-dev nlohmann-json3-dev
  libbox2d-dev libnlopt-cxx-dev libbenchmark-dev
  python3 python3-matplotlib python3-venv python3-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
else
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
fi

# The distribution's interpreter, whose headers python3-dev installed (not
# whatever python3 comes first on PATH).
python_modules=(nanobind scikit_build_core gymnasium pytest)
python_packages=(nanobind scikit-build-core gymnasium pytest)
if $python_extras; then
  python_modules+=(distributed)
  python_packages+=(distributed)
fi
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating the virtual environment .venv"
  /usr/bin/python3 -m venv .venv
fi
if .venv/bin/python -c "import $(IFS=,; echo "${python_modules[*]}")" 2>/dev/null; then
  echo "setup: .venv has ${python_packages[*]}"
else
  echo "setup: installing ${python_packages[*]} into .venv"
  .venv/bin/python -m pip install --quiet --disable-pip-version-check "${python_packages[@]}"
fi
