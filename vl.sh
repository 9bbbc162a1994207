#!/usr/bin/env bash
# vl's one entry point on a fresh Debian 12 machine. Each command installs the
# Debian packages it needs (if missing), configures and builds incrementally
# (ccache), then runs.
#
#   ./vl.sh demo     the main job on the built-in synthetic scenario: generate
#                    it, build a model, localize the queries, write the report
#   ./vl.sh test     the test suite (ctest), but for the Slurm test
#   ./vl.sh slurm-test  the CI scenario through a single-node Slurm started
#                    on this machine, against the local executor (installs
#                    SLURM_PACKAGES; skips, saying why, where it cannot run)
#   ./vl.sh sanitize the unit tests under AddressSanitizer + UBSan
#   ./vl.sh tsan     the threaded tests under ThreadSanitizer
#   ./vl.sh format   check formatting (clang-format, Google style)
#   ./vl.sh fuzz [S] fuzz the .vlm model loader (libFuzzer, clang) for S
#                    seconds (default 60) from a corpus of valid models
#   ./vl.sh build    just build (Release) into build/release
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git clang-format
  libeigen3-dev libopencv-dev libflann-dev libgeographiclib-dev libceres-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libsqlite3-dev
  libavformat-dev libavcodec-dev libavutil-dev libswresample-dev libswscale-dev
  libexif-dev libpugixml-dev libgtest-dev libgmock-dev libbenchmark-dev
  ffmpeg colmap gnuplot-nox chromium clang libclang-rt-14-dev
)
# Only for ./vl.sh slurm-test (vl-bench --executor slurm needs slurm-client
# on the submitting machine, nothing else).
SLURM_PACKAGES=(slurm-wlm slurm-client munge)

log() { printf '[vl.sh] %s\n' "$*" >&2; }

# ensure_packages [PACKAGE...]: installs the missing ones (default PACKAGES).
ensure_packages() {
  local missing=()
  [ $# -gt 0 ] || set -- "${PACKAGES[@]}"
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    log "installing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends \
      "${missing[@]}"
  fi
}

JOBS=${VL_JOBS:-$(nproc)}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/vl-ccache}
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
# Relative paths in the cache key: a fresh clone elsewhere (CI) hits the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$ROOT}
export CCACHE_NOHASHDIR=1

# configure_build DIR [cmake args...]; then build the given targets (or all).
configure() {
  local dir=$1
  shift
  if [ ! -f "$dir/build.ninja" ]; then
    cmake -S "$ROOT" -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER_LAUNCHER=ccache "$@"
  fi
}

build_release() {
  configure build/release -DCMAKE_BUILD_TYPE=Release
  cmake --build build/release -j "$JOBS" "$@"
}

cmd=${1:-help}
shift || true
case "$cmd" in
  build)
    ensure_packages
    build_release "$@"
    ;;
  demo)
    ensure_packages
    build_release
    out=${VL_DEMO_OUT:-$ROOT/out/demo}
    scenario=${VL_DEMO_SCENARIO:-$ROOT/scenarios/ci.yaml}
    log "synthetic street -> vl-build -> vl-localize -> report, in $out"
    build/release/bin/vl-bench "$scenario" --out "$out" "$@"
    log "report: $out/report.html ($out/report.md, $out/results.json)"
    ;;
  test)
    ensure_packages
    build_release
    ctest --test-dir build/release --output-on-failure -j "$JOBS" -LE slurm "$@"
    ;;
  slurm-test)
    ensure_packages
    # The test's own slurmd must run as root; as anyone else it skips, so
    # nothing is installed for it.
    if [ "$(id -u)" -eq 0 ]; then
      ensure_packages "${SLURM_PACKAGES[@]}" ||
        log "could not install ${SLURM_PACKAGES[*]}: the test will say it skipped"
    fi
    build_release
    # The datasets of an earlier CI-scenario run (the accuracy gate's) spare
    # the executor comparison making them twice (slurm_sweep_test.cc).
    export VL_SLURM_DATASETS=${VL_SLURM_DATASETS:-$ROOT/out/bench/ci}
    # Verbose, so that a skip says why.
    ctest --test-dir build/release -V -L slurm "$@"
    ;;
  sanitize)
    ensure_packages
    configure build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVL_SANITIZE=address,undefined \
      -DVL_BUILD_BENCHMARKS=OFF
    cmake --build build/asan -j "$JOBS"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir build/asan --output-on-failure -j "$JOBS" -LE slow "$@"
    ;;
  fuzz)
    ensure_packages
    seconds=${1:-60}
    configure build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
      -DCMAKE_CXX_COMPILER=clang++ -DVL_BUILD_FUZZERS=ON -DVL_BUILD_BENCHMARKS=OFF
    cmake --build build/fuzz -j "$JOBS" --target model_loader_fuzzer model_fuzz_seeds
    corpus=build/fuzz/corpus/model_loader
    build/fuzz/bin/model_fuzz_seeds "$corpus"
    # Crashes go to build/fuzz/artifacts/ (a non-zero exit fails CI).
    mkdir -p build/fuzz/artifacts
    build/fuzz/bin/model_loader_fuzzer -max_total_time="$seconds" -max_len=8192 \
      -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/ "$corpus"
    ;;
  tsan)
    # The tests that run threads (thread pool and queues, the model index
    # queried from the pool, the tracker, the pipeline in both modes), built
    # and run alone; VL_TSAN_TESTS="a b" picks binaries, arguments go to each
    # (e.g. --gtest_filter). Measured with a cold ccache, all five, on a
    # shared 2-core machine (load 13-20): 51 min wall, 443 s user + 72 s system
    # CPU (so ~4-5 min on 2 idle cores); pipeline_realtime_test alone 46 s
    # wall. Over the 8-minute budget as measured, so CI runs only base_test
    # and pipeline_realtime_test. OpenCV's TBB threads are not instrumented:
    # the pipeline tests turn them off (as vl-localize does).
    read -r -a tsan_tests <<<"${VL_TSAN_TESTS:-base_test model_test tracking_test pipeline_realtime_test pipeline_test}"
    ensure_packages
    configure build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVL_SANITIZE=thread \
      -DVL_BUILD_BENCHMARKS=OFF
    cmake --build build/tsan -j "$JOBS" --target "${tsan_tests[@]}"
    for t in "${tsan_tests[@]}"; do
      log "ThreadSanitizer: $t"
      TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build/tsan/bin/"$t" "$@"
    done
    ;;
  format)
    files=$(git ls-files '*.h' '*.cc')
    if [ -n "$files" ]; then
      # shellcheck disable=SC2086
      clang-format --dry-run -Werror $files
    fi
    log "formatting ok"
    ;;
  *)
    sed -n '2,15p' "$0"
    exit 2
    ;;
esac
