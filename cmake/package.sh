#!/usr/bin/env bash
# Builds the Debian package of pilesafe (docs/operations.md): the release build, then CPack.
#   cmake/package.sh      → build/release/pilesafe_<version>_amd64.deb
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmake/setup.sh build
(cd build/release && cpack -G DEB >/dev/null)
ls -l build/release/pilesafe_*.deb
