#!/usr/bin/env bash
# README command 1: install the packages, build, and open the demo case.
# With no display, runs the headless demo (hepatica-cli demo) instead.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HEPATICA_BUILD_DIR:-$here/build}"
bash "$here/scripts/install-deps.sh"
bash "$here/scripts/build.sh" "$build"
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  # Debian's VTK loads GL through GLX, so Qt must use xcb even on Wayland.
  export QT_QPA_PLATFORM=xcb
  exec "$build/bin/hepatica" --demo "$@"
else
  out="${HEPATICA_DEMO_DIR:-$here/demo-output}"
  echo "run.sh: no display found (DISPLAY is not set): running the headless demo into $out"
  exec "$build/bin/hepatica-cli" demo --output "$out"
fi
