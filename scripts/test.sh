#!/usr/bin/env bash
# README command 2: install the packages, build, and run the whole test
# suite (each GUI test on its own Xvfb). Exits non-zero when any test fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HEPATICA_BUILD_DIR:-$here/build}"
bash "$here/scripts/install-deps.sh"
bash "$here/scripts/build.sh" "$build"
cd "$build"
# Each GUI test starts an Xvfb of its own (tests/gui-test-launcher.sh, the
# CTest launcher of every GUI test): one server shared by the whole run once
# refused a connection under -j2 and aborted a test.
# Mesa's llvmpipe gives OpenGL 4.5; QT_QPA_PLATFORM=xcb because VTK uses GLX.
export QT_QPA_PLATFORM=xcb
export LIBGL_ALWAYS_SOFTWARE=1
ctest --output-on-failure --timeout 600 -j "${HEPATICA_TEST_JOBS:-2}" "$@"
