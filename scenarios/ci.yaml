# The CI gate: a small synthetic street (vl-synth --quick), one model, two
# cores, offline. vl-bench exits 3 if a figure below is missed.
#   vl-bench scenarios/ci.yaml --out out/bench/ci
# reports/baseline/results.json is this scenario's measured run; the report
# shows every figure's change against it.
name: ci
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: true}
    queries: [same-day, different-day]
build: {frame_step: 10, window: 300, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
# Thresholds set from the measured figures of the baseline run (2026-12-13,
# reports/baseline/results.json) with a margin of about 1.5x on errors and
# 0.05 on coverage:
#   same-day:      median 0.139 m, p95 1.22 m, coverage 1.00, rotation 9.9 deg
#   different-day: median 0.200 m, p95 1.17 m, coverage 1.00, rotation 10.0 deg
# The steady ~10 deg rotation error (raw poses too) looks like a frame
# convention offset between the localizer and the ground truth; the bound
# only stops it from growing. Re-measure and tighten when it is fixed.
expect:
  - {dataset: street, query: same-day, median_m: 0.21, p95_m: 1.8, coverage: 0.95, rotation_median_deg: 12}
  - {dataset: street, query: different-day, median_m: 0.30, p95_m: 1.8, coverage: 0.95, rotation_median_deg: 12}
