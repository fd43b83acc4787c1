#!/usr/bin/env bash
# Builds furrow_<version>-<revision>_amd64.deb from a release build (dependencies from install-deps.sh).
# To build and check it as CI does (lintian, unpacked binary runs), use packaging/check-package.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh
cmake --preset release -DFURROW_BUILD_TESTS=OFF
cmake --build --preset release
(cd build/release && cpack -G DEB)
ls -1 build/release/*.deb
