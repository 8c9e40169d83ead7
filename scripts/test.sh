#!/usr/bin/env bash
# README command 2: install the packages, build, and run the whole test
# suite (GUI tests under xvfb-run). Exits non-zero when any test fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HEPATICA_BUILD_DIR:-$here/build}"
bash "$here/scripts/install-deps.sh"
bash "$here/scripts/build.sh" "$build"
cd "$build"
# One X server for the whole run; GUI tests find it through DISPLAY.
# Mesa's llvmpipe gives OpenGL 4.5; QT_QPA_PLATFORM=xcb because VTK uses GLX.
export QT_QPA_PLATFORM=xcb
export LIBGL_ALWAYS_SOFTWARE=1
xvfb-run -a -s "-screen 0 1600x1000x24" \
  ctest --output-on-failure --timeout 600 -j "${HEPATICA_TEST_JOBS:-2}" "$@"
