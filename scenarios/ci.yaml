# The CI gate: a small synthetic street (vl-synth --quick), one model, two
# cores, offline; and a full-size street (vl-synth's default 1280x720 at
# 30 fps, a 9 s query) in real time on two cores, as fast as this machine
# and as a device 10 times slower. vl-bench exits 3 if a figure below is
# missed.
#   vl-bench scenarios/ci.yaml --out out/bench/ci
# reports/baseline/results.json is this scenario's measured run; the report
# shows every figure's change against it.
name: ci
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: true}
    queries: [same-day, different-day]
  - name: street-full
    synthetic: {world: street, seed: 1, length_m: 15}
    queries: [same-day]
    sweep: {mode: [realtime], slowdown: [1, 10]}
build: {frame_step: 10, window: 300, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
# Real-time settings run three times (seeds 0, 1, 2); their bounds gate the
# median of the three.
repeat: 3
# Bounds: about 3x the figures of reports/baseline/results.json (this
# scenario's measured run), for run-to-run variation (COLMAP's multi-threaded
# mapper and FLANN make models and matches differ slightly between runs);
# tight enough that a steady 10 degree roll error of the alignment fails
# them.
expect:
  - {dataset: street, query: same-day, raw_median_m: 0.08, raw_p95_m: 0.3,
     median_m: 0.08, p95_m: 0.3, coverage: 0.95, rotation_median_deg: 1.0}
  - {dataset: street, query: different-day, raw_median_m: 0.3, raw_p95_m: 1.0,
     median_m: 0.3, p95_m: 1.2, coverage: 0.95, rotation_median_deg: 1.5}
# Real time, the median of the repeats. As fast as this machine: about 2x
# the live errors of a run on a 2-core machine shared with other work; they
# catch a localizer that falls behind the frame rate (device poses/s,
# availability) or loses accuracy live, but a slower stage that still fits
# in the frame interval passes them (tracking 3x slower did).
  - {dataset: street-full, slowdown: 1, live_median_m: 0.10,
     live_p95_m: 0.20, availability: 0.90, device_poses_per_s: 27}
# Ten times slower, where every stage's cost counts: frames arrive every
# 3.3 ms of wall clock, so the pose rate follows the cost of tracking and
# the pose, and availability and live error follow matching's latency (the
# first pose waits for the first match). The pose rate follows the
# machine's speed: on idle 2-core machines the repeats' median has been 7.9
# to 15.8 device poses/s (single repeats 6.2 to 16.1; availability
# 0.69-0.85, live medians 0.09-0.24 m). With tracking made 3x slower it was
# 5.2-7.6 poses/s and availability 0.25-0.54: the bounds sit below the
# slowest idle run: every measured run of that regression fails on its
# availability, and on its pose rate only below 7. Another busy process on
# the two cores fails them too (down to 5.2 poses/s, live medians
# 0.74-1.55 m, beside a 2-thread COLMAP matcher): run this on an idle machine.
  - {dataset: street-full, slowdown: 10, live_median_m: 0.40,
     availability: 0.60, device_poses_per_s: 7}
