# Indoor: the synthetic cafe, all its queries (same-day, different-day,
# marks), two compressions, both core budgets, offline.
#   vl-bench scenarios/indoor.yaml --out out/bench/indoor
#
# Size: vl-synth's quick preset (640x360, 10 fps) with a 30 m room, so the
# sweep is a daily command; the full-size cafe takes over an hour to render
# on 2 cores before a single run. With 10 fps video, frame_step 4 and window
# 100 select and match about as densely in metres as frame_step 10 / window
# 300 at 30 fps.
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
# Bounds: about 2-3x the worst run of reports/baseline/indoor/results.json
# (a single frame's max about 2x), none looser than the targets (median
# <= 0.15 m same-day and <= 0.30 m different-day, >= 95% of frames with a
# pose, no filtered error above 5 m).
expect:
  - {dataset: cafe, query: same-day, median_m: 0.08, p95_m: 0.3, max_m: 3.0,
     raw_median_m: 0.07, raw_p95_m: 0.3, rotation_median_deg: 0.8,
     coverage: 0.95}
  - {dataset: cafe, query: different-day, median_m: 0.08, p95_m: 0.3,
     max_m: 1.5, raw_median_m: 0.07, raw_p95_m: 0.3, rotation_median_deg: 0.8,
     coverage: 0.95}
  - {dataset: cafe, query: marks, median_m: 0.03, p95_m: 0.06, max_m: 0.1,
     rotation_median_deg: 0.2, coverage: 0.95}
