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
# Thresholds set from the measured figures of four runs of this scenario
# (2026-12-13; the first is reports/baseline/results.json), as the worst of
# them plus a margin. Measured ranges:
#   same-day:      median 0.128-0.189 m, p95 0.73-1.60 m, raw (unfiltered)
#                  median 0.076-0.079 m, raw p95 0.121-0.125 m, coverage 1.00,
#                  rotation median 9.9-11.4 deg
#   different-day: median 0.167-0.327 m, p95 0.92-2.56 m, raw median
#                  0.148-0.161 m, raw p95 0.24-0.75 m, coverage 1.00,
#                  rotation median 9.9-10.7 deg
# The filtered figures vary from run to run (the filter predicts between raw
# poses, and which frames get one varies), so their bounds are loose; the raw
# median is steady and carries the tight bound. The steady ~10 deg rotation
# error (raw poses too) looks like a frame-convention offset between the
# localizer and the ground truth; its bound only stops it from growing.
# Re-measure and tighten when either changes.
expect:
  - {dataset: street, query: same-day, raw_median_m: 0.10, raw_p95_m: 0.2,
     median_m: 0.3, p95_m: 2.5, coverage: 0.95, rotation_median_deg: 13}
  - {dataset: street, query: different-day, raw_median_m: 0.2, raw_p95_m: 1.0,
     median_m: 0.45, p95_m: 3.5, coverage: 0.95, rotation_median_deg: 13}
