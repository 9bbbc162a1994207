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
# Thresholds set from the measured run in reports/baseline/results.json
# (2026-12-13, after survey-gt alignment started fitting camera orientations,
# which removed a steady 10 deg roll error), with a margin of about 3x for
# run-to-run variation (COLMAP's multi-threaded mapper and FLANN make models
# and matches differ slightly between runs). Measured:
#   same-day:      median 0.024 m, p95 0.090 m, raw median 0.021 m, raw p95
#                  0.098 m, coverage 1.00, rotation median 0.23 deg
#   different-day: median 0.105 m, p95 0.405 m, raw median 0.106 m, raw p95
#                  0.315 m, coverage 1.00, rotation median 0.46 deg
# The old roll error (same-day median 0.14 m, rotation 10 deg) fails these.
expect:
  - {dataset: street, query: same-day, raw_median_m: 0.08, raw_p95_m: 0.3,
     median_m: 0.08, p95_m: 0.3, coverage: 0.95, rotation_median_deg: 1.0}
  - {dataset: street, query: different-day, raw_median_m: 0.3, raw_p95_m: 1.0,
     median_m: 0.3, p95_m: 1.2, coverage: 0.95, rotation_median_deg: 1.5}
