#!/usr/bin/env bash
# The whole set-up of lbstall on Debian 12 in one command:
#   bash scripts/setup.sh run    install what is missing, build, run the main job (+ figures)
#   bash scripts/setup.sh test   install what is missing, build, run the test suite (all but
#                                the long `validation` label)
#   bash scripts/setup.sh validate  install, build with the validation tests, run them alone (published
#                                references at full resolution; tens of minutes)
#   bash scripts/setup.sh bench  install what is missing, build, run the kernel benchmarks
# Environment: BUILD_DIR (default build), RESULTS_DIR (default results), JOBS (default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
case "$mode" in
  run | test | validate | bench) ;;
  *) echo "usage: bash scripts/setup.sh run|test|validate|bench" >&2; exit 2 ;;
esac
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}

# Debian packages the build, the tests and the figures need.
packages=(cmake make g++ git libhdf5-dev libeigen3-dev libgtest-dev libbenchmark-dev libcli11-dev
          python3-numpy python3-h5py python3-matplotlib python3-pil)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  sudo=""
  if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || { echo "setup.sh: not root and no sudo: install ${missing[*]} as root" >&2; exit 2; }
    sudo="sudo -n"  # never wait for a password (CI has no terminal)
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

echo "== configuring and building in $build"
# The long validation tests are registered only for `validate` (tests/CMakeLists.txt).
validation=OFF
if [ "$mode" = validate ]; then validation=ON; fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLBSTALL_VALIDATION=$validation >/dev/null
cmake --build "$build" -j "$jobs"

case "$mode" in
  run) bash scripts/main_job.sh "$build" "${RESULTS_DIR:-results}" ;;
  test) ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE validation ;;
  validate) ctest --test-dir "$build" --output-on-failure -j "$jobs" -L validation ;;
  bench)
    "$build/bench/bench_kernels" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
    "$build/bench/bench_refinement" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
    "$build/bench/bench_body" ;;
esac
