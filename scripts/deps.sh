#!/usr/bin/env bash
# Installs the Debian packages irkgen's build and tests need, when run as root;
# otherwise prints the exact apt-get line and fails. Sourced by main.sh and
# test.sh, so both commands of the README do all the set-up.
irkgen_packages="cmake ninja-build g++ gcc clang libclang-rt-14-dev valgrind perl python3 libeigen3-dev libsundials-dev libgtest-dev gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"

irkgen_install_deps() {
  local missing=()
  for pkg in $irkgen_packages; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done
  [[ ${#missing[@]} -eq 0 ]] && return 0
  if [[ $(id -u) -ne 0 ]]; then
    echo "irkgen: missing Debian packages; install them with:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    return 1
  fi
  echo "irkgen: installing ${missing[*]}" >&2
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
}

# irkgen_build BUILD_DIR [targets...]: configures (once) and builds.
irkgen_build() {
  local dir=$1
  shift
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  if [[ ! -f $dir/build.ninja ]]; then
    cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  if [[ $# -gt 0 ]]; then
    cmake --build "$dir" --parallel "$(nproc)" --target "$@"
  else
    cmake --build "$dir" --parallel "$(nproc)"
  fi
}

# irkgen_report SCRIPT TARGET... -- ARGS...: the set-up of a report script:
# installs the packages and python3-matplotlib, builds the TARGETs in
# $IRKGEN_BUILD (default build/) and runs bench/SCRIPT --build BUILD ARGS
# with Debian's python3 (which has the matplotlib it installed).
irkgen_report() {
  local script=$1 root targets=()
  shift
  while [[ $# -gt 0 && $1 != -- ]]; do
    targets+=("$1")
    shift
  done
  [[ $# -gt 0 ]] && shift
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  irkgen_packages="$irkgen_packages python3-matplotlib"
  irkgen_install_deps
  local build=${IRKGEN_BUILD:-$root/build}
  irkgen_build "$build" "${targets[@]}"
  exec /usr/bin/python3 "$root/bench/$script" --build "$build" "$@"
}
