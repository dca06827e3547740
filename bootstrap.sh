#!/usr/bin/env bash
# One-step set-up for a fresh Debian 12 machine, then one of:
#   ./bootstrap.sh            install what is missing, configure, build, open the studio
#   ./bootstrap.sh test       same set-up, then the whole test suite headless (also the ASan/UBSan core run)
#   ./bootstrap.sh build      set-up and build only
# Idempotent: packages already installed are not touched, an existing build is only brought up to date.
# Works as root, or as a user with sudo.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
action="${1:-studio}"
[ $# -gt 0 ] && shift

packages=(
  cmake ninja-build g++ pkg-config
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-charts-dev qt6-svg-dev qt6-qpa-plugins
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libnlopt-dev libnlopt-cxx-dev nlohmann-json3-dev
  libvtk9-dev libbenchmark-dev ccache clang-format-14
  xvfb xauth libgl1-mesa-dri fonts-dejavu-core poppler-utils libsdformat-dev lua5.4 libxml2-utils
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
)
# Only the test suite needs these: a single-node Slurm cluster started in a temporary folder runs a
# campaign through the real sbatch (no system service is configured or started).
if [ "$action" = test ]; then
  packages+=(slurm-wlm munge)
fi

# Each stage prints how long it took, so a slow machine shows where the time goes.
stage_started=$SECONDS
stage_done() {
  echo "bootstrap: $1 took $((SECONDS - stage_started)) s"
  stage_started=$SECONDS
}

install_missing_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "bootstrap: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  echo "bootstrap: installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
}

# MAVRISK_CMAKE_ARGS (e.g. -DMAVRISK_WERROR=ON for a warnings-as-errors build) is passed to every
# configure; so are the arguments after the preset's name.
build_preset() {
  local preset="$1"
  shift
  if [ ! -f "build/$preset/CMakeCache.txt" ] || [ -n "${MAVRISK_CMAKE_ARGS:-}" ] || [ "$#" -gt 0 ]; then
    # shellcheck disable=SC2086  # the arguments are words
    cmake --preset "$preset" ${MAVRISK_CMAKE_ARGS:-} "$@" >/dev/null
  fi
  cmake --build --preset "$preset" -j "$(nproc)"
}

install_missing_packages
stage_done "checking/installing packages"
case "$action" in
  studio)
    build_preset release
    stage_done "release build"
    if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
      echo "bootstrap: built; no display found (DISPLAY is unset), so the studio cannot open here." >&2
      echo "bootstrap: run it on a desktop, or under Xvfb: xvfb-run -a build/release/app/mavrisk" >&2
      exit 1
    fi
    exec build/release/app/mavrisk "$@"
    ;;
  test)
    # Every tracked C++ file formatted as .clang-format says (only in a git checkout).
    if [ -e .git ]; then .ci/check-format; stage_done "format check"; fi
    # The whole tree (engine, studio, tests) with warnings as errors: a warning fails the run.
    build_preset release -DMAVRISK_WERROR=ON
    stage_done "release build (warnings as errors)"
    # GL tests (QOpenGLWidget/VTK) need an X server: the whole suite runs under Xvfb; others use offscreen.
    # MAVRISK_REQUIRE_ENVIRONMENT=1: a test that cannot run here (no X server, no pdftoppm) fails
    # instead of skipping itself.
    MAVRISK_REQUIRE_ENVIRONMENT=1 xvfb-run -a -s "-screen 0 1280x800x24" ctest --preset release -j 2 "$@"
    stage_done "release tests"
    # The engine and the CLI again under AddressSanitizer + UndefinedBehaviorSanitizer, run by the
    # core tests (their drivers compile as in the release tree, so the compiler cache has them).
    build_preset asan -DMAVRISK_WERROR=ON
    stage_done "asan build"
    ctest --preset asan -j 2 "$@"
    stage_done "asan tests"
    ;;
  build)
    build_preset release
    stage_done "release build"
    ;;
  *)
    echo "usage: ./bootstrap.sh [studio|test|build] [arguments]" >&2
    exit 2
    ;;
esac
