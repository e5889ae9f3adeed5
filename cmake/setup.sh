#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs the Debian packages pilesafe needs
# (idempotent; as root, or through sudo), configures and builds with the `release` preset,
# then runs the main job or the tests.
#
#   cmake/setup.sh deps    install missing Debian packages only
#   cmake/setup.sh build   deps + configure + build
#   cmake/setup.sh demo    build + the main job: piles unloaded from simulated Kinect clouds
#                          through pilesafed's detector (`demo noisy`: from noisy true poses)
#   cmake/setup.sh test    build + the whole test suite, the format check included, then every
#                          fuzz target for 10 s (the fuzz preset: clang, ASan + UBSan); what CI runs
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Only what the build uses, each with --no-install-recommends.
PACKAGES=(
  cmake ninja-build g++ ccache pkg-config git clang-format clang libclang-rt-14-dev
  libeigen3-dev libfcl-dev libfmt-dev libnlopt-cxx-dev
  libprotobuf-dev protobuf-compiler
  libbullet-dev libmujoco-dev libqhull-dev libpcl-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libxgboost-dev libsvm-dev libfreenect-dev libsystemd-dev systemd dpkg-dev iproute2 python3 openssl
  libgtest-dev libgmock-dev libbenchmark-dev libfaketime fastdds-tools chromium
)

log() { printf '[setup] %s\n' "$*" >&2; }
usage() { sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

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

# The independent readers some tests check pilesafe's files with (tests/node/package.json,
# pinned by its package-lock.json). Node.js from Debian when the machine has no npm.
install_node_packages() {
  if ! command -v npm > /dev/null; then
    local sudo=()
    ((EUID == 0)) || sudo=(sudo)
    log "installing: nodejs npm"
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends nodejs npm
  fi
  log "installing tests/node's packages"
  for attempt in 1 2 3; do
    npm ci --prefix tests/node --no-audit --no-fund --loglevel=error && return
    log "npm ci failed (attempt $attempt of 3)"
    sleep 5
  done
  return 1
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
    input=${2:-clouds}
    [[ $input == clouds || $input == noisy ]] || { usage >&2; exit 2; }
    build
    pilesafe=build/release/tools/pilesafe/pilesafe
    # Three piles, seeds fixed here and not chosen for their outcome. DDS domain 42, shared memory
    # and UDP on 127.0.0.1 only.
    seeds=(7 8 9)
    if [[ $input == clouds ]]; then
      # The cell publishes a simulated Kinect cloud of each scan; pilesafed's detector turns it into
      # an incomplete detection, which its refiner, support and decision services rank.
      config=deploy/demo/loopback_clouds.json
      detections=(--detections clouds)
      what="simulated Kinect clouds, detected by pilesafed's detector"
    else
      # The true poses with 1 cm / 1° of Gaussian noise, their covariance carried to pilesafe.
      config=deploy/demo/loopback.json
      detections=(--detections noisy --noise-t 0.01 --noise-r-deg 1)
      what="noisy detections (1 cm / 1°)"
    fi
    log "main job: ${#seeds[@]} mixed 15-object piles settled with Bullet, unloaded through pilesafed over DDS from $what"
    build/release/services/pilesafed --config "$config" 2>build/demo_pilesafed.log &
    daemon=$!
    trap 'kill "$daemon" 2>/dev/null || true' EXIT
    log "pilesafed running (pid $daemon, log build/demo_pilesafed.log)"
    declare -A removed=() moved=() disturbed=()
    for seed in "${seeds[@]}"; do
      "$pilesafe" generate --kind mix --objects 15 --seed "$seed" -o "build/demo_pile_$seed.json" >/dev/null
      for policy in pilesafe topmost; do
        log "pile $seed, the arm taking $([[ $policy == pilesafe ]] && echo "pilesafe's best candidate" || echo "the topmost object")"
        "$pilesafe" cell "build/demo_pile_$seed.json" --config "$config" --policy "$policy" "${detections[@]}" --seed "$seed" |
          tee build/demo_last.txt | tail -n 1
        # The last line: "<policy>: removed R of N objects; M removals moved something, D objects disturbed ..."
        read -r r m d < <(tail -n 1 build/demo_last.txt |
          sed -E 's/.*removed ([0-9]+) of [0-9]+ objects; ([0-9]+) removals moved something, ([0-9]+) objects disturbed.*/\1 \2 \3/')
        removed[$policy]=$((${removed[$policy]:-0} + r))
        moved[$policy]=$((${moved[$policy]:-0} + m))
        disturbed[$policy]=$((${disturbed[$policy]:-0} + d))
      done
    done
    for policy in pilesafe topmost; do
      log "total, $policy: removed ${removed[$policy]} of $((15 * ${#seeds[@]})) objects; ${moved[$policy]} removals moved something, ${disturbed[$policy]} objects disturbed"
    done
    kill -TERM "$daemon"
    wait "$daemon"
    trap - EXIT
    ;;
  test)
    build
    install_node_packages
    ctest --preset release
    tools/fuzz.sh --time 10 --jobs 2 --seed 1  # smoke runs (docs/testing.md, "Fuzzing")
    ;;
  -h | --help) usage ;;
  *)
    usage >&2
    exit 2
    ;;
esac
