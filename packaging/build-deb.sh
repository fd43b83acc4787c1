#!/usr/bin/env bash
# Builds furrow_<version>_amd64.deb from a release build (dependencies from install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh
apt-get install -y -qq dpkg-dev file >/dev/null 2>&1 || true   # dpkg-shlibdeps for the Depends line
cmake --preset release -DFURROW_BUILD_TESTS=OFF
cmake --build --preset release
(cd build/release && cpack -G DEB)
ls -1 build/release/*.deb
