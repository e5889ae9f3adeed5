#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs the Debian packages pilesafe needs
# (idempotent; as root, or through sudo), configures and builds with the `release` preset,
# then runs the main job or the tests.
#
#   cmake/setup.sh deps    install missing Debian packages only
#   cmake/setup.sh build   deps + configure + build
#   cmake/setup.sh demo    build + the main job
#   cmake/setup.sh test    build + the whole test suite, the format check included (what CI runs)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Only what the build uses, each with --no-install-recommends.
PACKAGES=(
  cmake ninja-build g++ ccache pkg-config git clang-format
  libeigen3-dev libfcl-dev libfmt-dev libnlopt-cxx-dev
  libprotobuf-dev protobuf-compiler
  libbullet-dev libpcl-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libxgboost-dev libsvm-dev libfreenect-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)

log() { printf '[setup] %s\n' "$*" >&2; }
usage() { sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

install_deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]} == 0)); then
    log "all ${#PACKAGES[@]} Debian packages present"
    return
  fi
  local sudo=()
  ((EUID == 0)) || sudo=(sudo)
  log "installing: ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  install_deps
  cmake --preset release
  cmake --build --preset release
}

case "${1:-}" in
  deps) install_deps ;;
  build) build ;;
  demo)
    build
    pilesafe=build/release/tools/pilesafe/pilesafe
    config=deploy/config/loopback.json  # DDS domain 42, shared memory + UDP on 127.0.0.1 only
    log "main job: a 20-object pile settled with Bullet, unloaded through pilesafed over DDS"
    "$pilesafe" generate --kind mix --objects 20 --seed 7 -o build/demo_pile.json
    build/release/services/pilesafed --config "$config" 2>build/demo_pilesafed.log &
    daemon=$!
    trap 'kill "$daemon" 2>/dev/null || true' EXIT
    log "pilesafed running (pid $daemon, log build/demo_pilesafed.log); the simulated cell takes pilesafe's best candidate"
    "$pilesafe" cell build/demo_pile.json --config "$config"
    log "the same pile, the arm taking the topmost object instead"
    "$pilesafe" cell build/demo_pile.json --config "$config" --policy topmost
    kill -TERM "$daemon"
    wait "$daemon"
    trap - EXIT
    ;;
  test)
    build
    ctest --preset release
    ;;
  -h | --help) usage ;;
  *)
    usage >&2
    exit 2
    ;;
esac
