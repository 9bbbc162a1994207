# Outdoor: the synthetic street, all three query kinds (same-day,
# different-day, marks), three compressions, both core budgets, offline and
# real time.
#   vl-bench scenarios/outdoor.yaml --out out/bench/outdoor
#
# Size: vl-synth's quick preset (640x360, 10 fps) on a 30 m street, so the
# 36-run sweep is a daily command; a full-size street (1280x720, 30 fps) makes
# every run ~1200 frames and its model most of an hour on 2 cores. With 10 fps
# video, frame_step 4 and window 100 select and match about as densely in
# metres as frame_step 10 / window 300 at 30 fps, and min_frames 5 of ~45
# selected frames plays the role of 10 of ~120.
name: outdoor
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: true, length_m: 30}
    queries: [same-day, different-day, marks]
build: {frame_step: 4, window: 100, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
    - {min_frames: 5, descriptors: all}
    - {min_frames: 5, descriptors: mean}
  cores: [2, 1]
  mode: [offline, realtime]
# Bounds: about 2x the worst run of reports/baseline/outdoor/results.json (this
# scenario's measured run; the report shows each figure's change against it),
# none looser than the targets (same-day median <= 0.15 m, different-day
# <= 0.30 m, >= 95% of frames with a pose, no filtered error above 5 m).
# Each bound applies to every run of its dataset and query, offline and real
# time alike.
expect:
  - {dataset: street, query: same-day, median_m: 0.12, p95_m: 1.0,
     max_m: 4.0, raw_median_m: 0.12, raw_p95_m: 0.8,
     rotation_median_deg: 0.6, coverage: 0.95}
  - {dataset: street, query: different-day, median_m: 0.3, p95_m: 1.5,
     max_m: 5.0, raw_median_m: 0.4, raw_p95_m: 1.2, rotation_median_deg: 1.4,
     coverage: 0.95}
  - {dataset: street, query: marks, median_m: 0.04, p95_m: 0.08, max_m: 0.15,
     rotation_median_deg: 0.2, coverage: 0.95}
