#!/usr/bin/env bash
# ctest's SlurmSweep: starts a single-node Slurm (local_slurm.sh) in a fresh
# temporary folder, runs slurm_sweep_test (its argument) against it, and stops
# it and removes the folder however the test ends. Exits 77, which ctest
# counts as skipped, saying why, where Slurm cannot run here.
#   slurm_test.sh BUILD/bin/slurm_sweep_test [gtest flags]
# VL_KEEP_SLURM_WORK=1 keeps the folder (cluster logs, both sweeps).
set -uo pipefail
test_bin=${1:?usage: slurm_test.sh SLURM_SWEEP_TEST [gtest flags]}
shift
here=$(cd "$(dirname "$0")" && pwd)

skip() {
  echo "SKIPPED: $*"
  exit 77
}

for tool in slurmctld slurmd munged mungekey munge sbatch squeue scancel scontrol sinfo; do
  command -v "$tool" >/dev/null ||
    skip "$tool not found (Debian packages slurm-wlm, slurm-client and munge; ./vl.sh slurm-test installs them)"
done
[ "$(id -u)" -eq 0 ] || skip "a private slurmd must run as root to start jobs (this is uid $(id -u))"

work=$(mktemp -d "${TMPDIR:-/tmp}/vl_slurm.XXXXXX")
cleanup() {
  "$here/local_slurm.sh" stop "$work/cluster"
  if [ "${VL_KEEP_SLURM_WORK:-0}" = 1 ]; then
    echo "kept $work"
  else
    rm -rf "$work"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if ! SLURM_CONF=$("$here/local_slurm.sh" start "$work/cluster"); then
  echo "could not start the test cluster; its logs:"
  tail -n 20 "$work"/cluster/*.log 2>/dev/null
  exit 1
fi
export SLURM_CONF
export VL_SLURM_WORK=$work/runs
mkdir -p "$VL_SLURM_WORK"
"$test_bin" "$@" 2>&1 | tee "$work/test.out"
status=${PIPESTATUS[0]}
if [ "$status" -ne 0 ]; then
  echo "slurm_sweep_test failed ($status); the cluster's logs:"
  tail -n 20 "$work"/cluster/*.log "$work"/runs/*.log 2>/dev/null
  # Last, where a truncated CI log still shows them: the test's failures.
  echo "slurm_sweep_test's failures:"
  grep -A 12 ': Failure$' "$work/test.out" | cut -c 1-400
  grep '^\[  FAILED  \]' "$work/test.out"
fi
exit "$status"
