# Indoor: the synthetic cafe, all its queries (same-day, different-day,
# marks), two compressions, both core budgets, offline.
#   vl-bench scenarios/indoor.yaml --out out/bench/indoor
#
# Size: vl-synth's quick preset (640x360, 10 fps) with a 30 m room. The
# full-size cafe (60 m, 1280x720, 30 fps) renders at about 1 frame/s on the
# 2-core machine: over an hour for its survey and queries before a single run,
# and each localize run is then ~1200 frames. That is not a daily command, so
# this scenario keeps the room, its texture and the query kinds and cuts the
# pixels and frames. With 10 fps video, frame_step 4 and window 100 select and
# match about as densely in metres as frame_step 10 / window 300 at 30 fps.
name: indoor
datasets:
  - name: cafe
    synthetic: {world: cafe, seed: 1, quick: true, length_m: 30}
build: {frame_step: 4, window: 100, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
    - {min_frames: 5, descriptors: mean}
  cores: [2, 1]
  mode: [offline]
# Thresholds from two measured runs on 2026-12-13 (2 shared cores): A, the
# first (779 s end to end including generation and both models), and B, a
# fresh clone at f1b06c2 after ./vl.sh build (about 6 min; B is
# reports/baseline/indoor/results.json). Min..max over the four compression x
# core settings, A then B:
#   same-day (208 frames):      median 0.021..0.035 / 0.022..0.032 m,
#     p95 0.070..0.120 / 0.070..0.130 m, max 0.19..0.31 / 0.17..1.51 m,
#     raw median 0.018..0.026 / 0.019..0.027 m, raw p95 0.084..0.117 /
#     0.073..0.130 m, rotation median 0.26..0.29 / 0.26..0.29 deg,
#     coverage 1.00 / 1.00
#   different-day (172 frames): median 0.027..0.032 / 0.027..0.030 m,
#     p95 0.092..0.132 / 0.096..0.100 m, max 0.15..0.64 / 0.17..0.33 m,
#     raw median 0.021..0.024 / 0.022..0.024 m, raw p95 0.112..0.129 /
#     0.111..0.123 m, rotation median 0.25..0.27 / 0.26..0.27 deg
#   marks (19 stills):          median 0.008..0.011 / 0.007..0.008 m,
#     p95 0.020..0.023 / 0.019..0.024 m, max 0.02..0.03 m, rotation median
#     0.05..0.09 deg, coverage 1.00
# Bounds are about 2-3x the worst run (max, a single frame, about 2x), none
# looser than issue 6's targets (median <= 0.15 m same-day and <= 0.30 m
# different-day, >= 95% of frames with a pose, no filtered error above 5 m).
expect:
  - {dataset: cafe, query: same-day, median_m: 0.08, p95_m: 0.3, max_m: 3.0,
     raw_median_m: 0.07, raw_p95_m: 0.3, rotation_median_deg: 0.8,
     coverage: 0.95}
  - {dataset: cafe, query: different-day, median_m: 0.08, p95_m: 0.3,
     max_m: 1.5, raw_median_m: 0.07, raw_p95_m: 0.3, rotation_median_deg: 0.8,
     coverage: 0.95}
  - {dataset: cafe, query: marks, median_m: 0.03, p95_m: 0.06, max_m: 0.1,
     rotation_median_deg: 0.2, coverage: 0.95}
