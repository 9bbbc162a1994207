# The CI gate: a small synthetic street (vl-synth --quick), one model, two
# cores, offline. vl-bench exits 3 if a figure below is missed.
#   vl-bench scenarios/ci.yaml --out out/bench/ci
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
# Thresholds: provisional bounds from the project's sub-metre goal, because
# vl-localize did not yet exist when this file was written, so nothing could
# be measured. Once a run has been measured, replace them with the measured
# figures plus a margin (about 1.5x the errors, coverage minus 0.05) and say
# so here, so that a real regression trips the gate.
expect:
  - {dataset: street, query: same-day, median_m: 0.5, p95_m: 2.0, coverage: 0.8}
  - {dataset: street, query: different-day, median_m: 1.0, p95_m: 3.0, coverage: 0.6}
