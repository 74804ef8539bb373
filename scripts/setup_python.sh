#!/usr/bin/env bash
# The Python package's virtual environments, after scripts/setup.sh has
# installed the distribution packages (python3-venv, python3-dev among them).
# Safe to run again: it installs only what is missing.
#   scripts/setup_python.sh             .venv: what the package builds with
#                                       (nanobind, scikit-build-core) and is
#                                       tested with (gymnasium, pytest, dask's
#                                       distributed for the LocalCluster sweep)
#   scripts/setup_python.sh --with-sb3  also .venv-sb3, for the Stable-Baselines3
#                                       example (examples/python/ppo_gem.py)
#
# .venv-sb3: the distribution's python3-torch (1.13) seen through a virtual
# environment with system site packages, gymnasium 0.29.1 (the last that
# stable-baselines3 2.3 accepts, and the one the imitation stack pins), and
# stable-baselines3 2.3.2 (the last release that supports torch 1.13)
# installed with --no-deps, since the distribution's torch reports a version
# (1.13.0a0) that pip's resolver rejects. scripts/test.sh installs plots
# into it and runs the tests there too when it exists.
set -euo pipefail
cd "$(dirname "$0")/.."

with_sb3=false
for argument in "$@"; do
  case "$argument" in
    --with-sb3) with_sb3=true ;;
    *) echo "setup_python: unknown option '$argument' (known: --with-sb3)" >&2; exit 2 ;;
  esac
done

# Creates the virtual environment $1 (extra `venv` options after it) unless
# it exists, and pip-installs the packages after `--` unless every module of
# the list before `--` imports.
make_venv() {
  local venv=$1; shift
  local venv_options=() modules=()
  while [ "$1" != "--modules" ]; do venv_options+=("$1"); shift; done
  shift
  while [ "$1" != "--" ]; do modules+=("$1"); shift; done
  shift
  if [ ! -x "$venv/bin/python" ]; then
    echo "setup_python: creating the virtual environment $venv"
    # The distribution's interpreter, whose headers python3-dev installed
    # (not whatever python3 comes first on PATH).
    /usr/bin/python3 -m venv "${venv_options[@]}" "$venv"
  fi
  if "$venv/bin/python" -c "import $(IFS=,; echo "${modules[*]}")" 2>/dev/null; then
    echo "setup_python: $venv has ${modules[*]}"
  else
    echo "setup_python: installing $* into $venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$@"
  fi
  # scripts/test.sh runs the environment's own bin/pytest. With
  # --system-site-packages, a pytest the distribution installed
  # (python3-pytest) imports and satisfies pip, yet leaves no script in the
  # environment: --ignore-installed puts pytest itself there, so the test
  # command does not depend on what else the machine has.
  if [ ! -x "$venv/bin/pytest" ]; then
    echo "setup_python: installing pytest into $venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --ignore-installed pytest
  fi
}

make_venv .venv --modules nanobind scikit_build_core gymnasium pytest distributed mypy \
  -- nanobind scikit-build-core gymnasium pytest distributed mypy

if $with_sb3; then
  if ! dpkg-query -W -f='${Status}' python3-torch 2>/dev/null | grep -q "install ok installed"; then
    sudo_cmd=()
    if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
    # About 140 MB to download, 590 MB installed (174 packages).
    echo "setup_python: installing python3-torch and python3-pandas (dpkg's output is in build/apt-torch.log)"
    mkdir -p build
    "${sudo_cmd[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
      python3-torch python3-pandas >build/apt-torch.log
  fi
  make_venv .venv-sb3 --system-site-packages --modules nanobind scikit_build_core gymnasium pytest torch \
    -- nanobind scikit-build-core 'gymnasium==0.29.1' pytest
  if ! .venv-sb3/bin/python -c "import stable_baselines3" 2>/dev/null; then
    echo "setup_python: installing stable-baselines3 2.3.2 (--no-deps) into .venv-sb3"
    .venv-sb3/bin/python -m pip install --quiet --disable-pip-version-check --no-deps 'stable-baselines3==2.3.2'
  fi
fi
