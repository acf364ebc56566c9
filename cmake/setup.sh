#!/usr/bin/env bash
# One-step set-up for a fresh Debian 12 machine (idempotent).
#   cmake/setup.sh deps   install the Debian packages the build needs (nothing else)
#   cmake/setup.sh run    deps + Release build of the CLI + the default study into results/
#   cmake/setup.sh test   deps + Release build (no benchmarks) + the whole test suite (ctest)
#   cmake/setup.sh format rewrites the C++ sources as .clang-format says (the test command checks it)
#   cmake/setup.sh odr    deps + the CLI linked with GCC's LTO and -Werror=odr: fails on a type
#                         or inline function defined twice with different bodies (One Definition Rule)
#   cmake/setup.sh sanitize   deps + ASan/UBSan build (no benchmarks) + the whole test suite under
#                         the sanitizers (third-party leaks: cmake/lsan.supp)
#   cmake/setup.sh python deps + the Python module in the Release build (docs/python.md):
#                         PYTHONPATH=build/release/python python3 -c 'import needlesteer'
set -euo pipefail
cd "$(dirname "$0")/.."
action=${1:-test}

# Exactly what the build uses; the module -dev packages of OpenCV, never the 1.4 GB metapackage.
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsuitesparse-dev libopenblas-dev libyaml-cpp-dev libtbb-dev
  libsqlite3-dev sqlite3 libcli11-dev nlohmann-json3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgmsh-dev libgtest-dev libgmock-dev libbenchmark-dev
  clang-format-14   # the format check of the test command (tests/format/check_format.sh)
  libtorch-dev
  slurm-wlm munge   # the cluster test (tests/cluster): a single-node SLURM cluster runs the job array
  pybind11-dev python3-dev python3-numpy python3-pytest   # the Python module (python/) and its tests
)

install_deps() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

jobs=$(nproc)
# Configures and builds a preset (extra arguments go to the build: --target ...).
build() {
  local preset=$1
  shift
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs" "$@"
}

case "$action" in
  deps) install_deps ;;
  run)
    install_deps
    build release --target needlesteer
    ./build/release/needlesteer study studies/gel_straight.yaml
    ./build/release/needlesteer results results/gel_straight.sqlite ;;
  test)
    install_deps
    build ci
    ctest --preset ci ;;
  format)
    install_deps
    tests/format/check_format.sh --fix ;;
  odr)
    install_deps
    build odr ;;
  sanitize)
    install_deps
    build asan
    ctest --preset asan ;;
  python)
    install_deps
    build release --target needlesteer needlesteer_python
    echo "setup: PYTHONPATH=build/release/python python3 -c 'import needlesteer' (docs/python.md)" >&2 ;;
  *) echo "usage: cmake/setup.sh deps|run|test|format|odr|sanitize|python" >&2; exit 64 ;;
esac
