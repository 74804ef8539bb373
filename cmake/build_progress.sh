#!/bin/sh
# Progress lines on the terminal during `pip install .`: pip keeps the build
# backend's output to itself unless -v is given, so a build that takes
# minutes shows only a spinner. This writes short lines to the controlling
# terminal (/dev/tty) instead, and nothing at all when there is none (CI, a
# cron job, any run without a terminal): the build's own output, files and
# exit code are the same either way. cmake/build_progress.cmake wires it in
# when PLOTS_BUILD_PROGRESS is on (pyproject.toml turns it on).
#
#   build_progress.sh configured STATE_DIR MESSAGE...
#       writes "[plots] MESSAGE" and starts the count of compiled files again
#       (at the end of the configure step, which runs before every build)
#   build_progress.sh compile STATE_DIR SOURCE_DIR COMMAND...
#       runs COMMAND (the compiler, or another launcher such as ccache and
#       then the compiler) and returns its exit code; when it succeeded,
#       writes "[plots] compiled N of M: FILE", M being the files the build
#       tree compiles (STATE_DIR/total, written at configure time) and N
#       those compiled since the configure step.

# Opening the terminal fails when the process has none. `true` is a regular
# built-in: a failed redirection fails the command, not the shell.
has_terminal() { { true >/dev/tty; } 2>/dev/null; }

mode=$1
state=$2
shift 2
case "$mode" in
  configured)
    : >"$state/compiled" 2>/dev/null
    if has_terminal; then printf '\r\033[K[plots] %s\n' "$*" >/dev/tty; fi
    exit 0
    ;;
  compile)
    source_dir=$1
    shift
    if ! has_terminal; then exec "$@"; fi
    "$@"
    status=$?
    [ "$status" -eq 0 ] || exit "$status"
    file=
    previous=
    for argument in "$@"; do
      [ "$previous" = -c ] && file=$argument
      previous=$argument
    done
    file=${file#"$source_dir"/}
    # One byte per compiled file, appended (O_APPEND: parallel compiles do
    # not lose a count); its size is the count.
    printf x >>"$state/compiled"
    compiled=$(wc -c <"$state/compiled")
    total=$(cat "$state/total" 2>/dev/null || echo '?')
    printf '\r\033[K[plots] compiled %s of %s: %s\n' "$((compiled))" "$total" "$file" 2>/dev/null >/dev/tty
    exit 0
    ;;
  *)
    echo "build_progress.sh: unknown mode '$mode' (known: configured, compile)" >&2
    exit 2
    ;;
esac
