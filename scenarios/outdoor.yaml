# Outdoor: the synthetic street, all three query kinds (same-day,
# different-day, marks), the compression settings of issue 6, both core
# budgets, offline and real-time.
#   vl-bench scenarios/outdoor.yaml --out out/bench/outdoor
#
# Size: vl-synth's quick preset (640x360, 10 fps) on a 30 m street. The
# full-size street (60 m, 1280x720, 30 fps) renders at about 10-11 frames/s
# on 2 idle cores (synth_render_benchmark; ~1 frame/s on the loaded machine
# of 2026-12-13), but every localize run is then ~1200 frames of 1280x720 and
# its model takes most of an hour (localizer/tools/builder/README.md), so its
# 36-run sweep would take hours: not a daily command. This keeps the street, the query kinds and the full sweep, and
# cuts pixels and frames. With 10 fps video, frame_step 4 and window 100
# select and match about as densely in metres as frame_step 10 / window 300
# at 30 fps; min_frames 5 of ~45 selected frames plays the role of 10 of ~120.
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
# Thresholds from two measured runs on 2026-12-13 (2 shared cores): A, the
# first (1390 s end to end including generation and the three models, with
# other builds running), and B, a fresh clone at f1b06c2 after ./vl.sh build
# (998 s). Min..max over the six
# compression x core settings, offline / realtime, A then B:
#   same-day (207 frames):      median 0.020..0.043 / 0.031..0.066 m (A),
#     0.019..0.042 / 0.019..0.058 m (B); p95 up to 0.21 / 0.21 m (A),
#     0.16 / 0.55 m (B); max up to 1.20 / 1.96 m (A), 0.47 / 1.27 m (B);
#     raw p95 up to 0.22 / 0.20 m (A), 0.19 / 0.41 m (B); rotation median
#     0.19..0.30 deg; coverage 1.00 / 0.62..0.86 (A), 1.00 / 0.94..0.99 (B)
#   different-day (171 frames): median 0.064..0.190 / 0.084..0.220 m (A),
#     0.060..0.146 / 0.067..0.211 m (B); p95 up to 0.75 / 0.85 m (A),
#     0.58 / 0.74 m (B); max up to 2.02 / 2.28 m (A), 1.40 / 2.38 m (B);
#     raw median up to 0.21 m, raw p95 up to 0.62 m; rotation median
#     0.29..0.70 deg; coverage 1.00 / 0.68..0.88 (A), 1.00 / 0.96..0.98 (B)
#   marks (19 stills):          offline median 0.008..0.013 m, p95
#     0.014..0.032 m, max 0.02..0.05 m, rotation 0.07..0.10 deg, coverage 1.00
# C, 2026-12-14 00:37-00:50 on the quiet machine (load ~1), commit 27ee4e9
# (LK window 15, 300 tracked points; marks matched as they arrive in real
# time), 13 min end to end; C is reports/baseline/outdoor/results.json:
#   same-day:      median 0.020..0.033 / 0.016..0.039 m, p95 up to 0.18 /
#     0.54 m, max up to 1.02 / 1.16 m, coverage 1.00 / 0.99..1.00
#   different-day: median 0.072..0.202 / 0.048..0.236 m, p95 up to 0.69 /
#     0.76 m, max up to 1.93 / 1.87 m, coverage 1.00 / 0.99
#   marks:         median 0.006..0.011 / 0.006..0.007 m, coverage 1.00 / 1.00
#   real-time runs keep up with the 10 fps video (9.9-10.0 poses/s).
# Bounds are about 2x the worst run, capped at issue 6's targets (same-day
# median <= 0.15 m, different-day <= 0.30 m, >= 95% of frames with a pose, no
# filtered error above 5 m). A and B exited 3 on real-time coverage (and, in
# B, on the marks in real time, since fixed); C meets every expectation.
# An expectation cannot yet be limited to one mode (no `mode:` key).
expect:
  - {dataset: street, query: same-day, median_m: 0.12, p95_m: 1.0,
     max_m: 4.0, raw_median_m: 0.12, raw_p95_m: 0.8,
     rotation_median_deg: 0.6, coverage: 0.95}
  - {dataset: street, query: different-day, median_m: 0.3, p95_m: 1.5,
     max_m: 5.0, raw_median_m: 0.4, raw_p95_m: 1.2, rotation_median_deg: 1.4,
     coverage: 0.95}
  - {dataset: street, query: marks, median_m: 0.04, p95_m: 0.08, max_m: 0.15,
     rotation_median_deg: 0.2, coverage: 0.95}
