#!/usr/bin/env bash
# Launcher of every GUI test (and of its --gtest_list_tests at discovery):
#   gui-test-launcher.sh TEST_BINARY [ARGS...]
# runs the command on an X server of its own. Under `ctest -j2` one shared
# Xvfb once refused a connection ("qt.qpa.xcb: could not connect to display
# :99") and aborted a test that had nothing wrong; with a server per test no
# test depends on another's server. Xvfb picks a free display itself
# (-displayfd), so parallel starts cannot collide on a number the way two
# `xvfb-run -a` can.
set -uo pipefail

export QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-xcb}"       # VTK renders through GLX
export LIBGL_ALWAYS_SOFTWARE="${LIBGL_ALWAYS_SOFTWARE:-1}" # llvmpipe: OpenGL 4.5
screen="${HEPATICA_TEST_SCREEN:-1600x1000x24}"
name="$(basename "${1:-?}")"

if ! command -v Xvfb >/dev/null 2>&1; then
  if [ -n "${DISPLAY:-}" ]; then
    exec "$@"
  fi
  echo "gui-test-launcher: $name: Xvfb is not installed (package xvfb) and DISPLAY is not set: no display to run on" >&2
  exit 1
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/hepatica-xvfb.XXXXXX")"
xvfb_pid=""
test_pid=""
cleanup() {
  [ -n "$test_pid" ] && kill "$test_pid" 2>/dev/null
  if [ -n "$xvfb_pid" ]; then
    kill "$xvfb_pid" 2>/dev/null
    wait "$xvfb_pid" 2>/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# Xvfb writes the display number to fd 3 once it accepts connections.
Xvfb -displayfd 3 -screen 0 "$screen" -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xvfb_pid=$!
display=""
for _ in $(seq 1 300); do
  if [ "$(wc -l <"$work/display")" -ge 1 ]; then
    display="$(head -n 1 "$work/display")"
    break
  fi
  if ! kill -0 "$xvfb_pid" 2>/dev/null; then
    echo "gui-test-launcher: $name: Xvfb exited before it was ready:" >&2
    cat "$work/xvfb.log" >&2
    exit 1
  fi
  sleep 0.1
done
if [ -z "$display" ]; then
  echo "gui-test-launcher: $name: Xvfb gave no display within 30 s:" >&2
  cat "$work/xvfb.log" >&2
  exit 1
fi

export DISPLAY=":$display"
"$@" &
test_pid=$!
wait "$test_pid"
rc=$?
test_pid=""
exit "$rc"
