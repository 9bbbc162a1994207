# KITTI odometry sequence 07 (first 160 frames, ../shared/datasets/kitti).
# Import it first, from the repository root:
#   vl-data import kitti ../shared/datasets/kitti 07 --out out/data/kitti-07
# which writes out/data/kitti-07/dataset.yaml (the path below is relative to this
# file; out/ is ignored by git): even frames are the survey, odd frames the
# query. Then:
#   vl-bench scenarios/kitti.yaml --out out/bench/kitti
# KITTI poses are relative to the first camera, so the model is aligned to
# the survey ground truth. Every survey frame is used (frame_step 1): the car
# pulls away from rest, and with every second survey frame (4 m apart at
# speed) COLMAP's map of the first metres comes out distorted. Monocular
# drift leaves the map's alignment residuals uneven (rms over 4x their
# median) but none metres off, so the model passes its checks. The method
# `colmap` also localizes the query with COLMAP's own tools on the same survey
# frames (scenarios/README.md), so the bounds compare vl with COLMAP in one
# run. Trajectories of other systems are scored beside them with a file
# method, e.g. `{name: orb-slam3, file: "../out/orb/{dataset}-{query}.txt"}`
# (TUM; `format: kitti` with `times:` for KITTI pose files).
# Each run's page marks both methods' tail frames (above their own p95): they
# are where the map drifted, at its start and end, the same frames for vl and
# for COLMAP; scenarios/kitti-priors.yaml builds the model with survey priors.
# Two build settings differ from vl-build's defaults. The matching window is
# vl-build's own (window: 0, 10 s of video and 14 m of travel), and the
# survey's SIFT contrast threshold is 0.02, as much as COLMAP's extractor
# detects, instead of OpenCV's 0.04: on KITTI's grey frames the map gains
# points (8288 -> 10724 at seed 0) and its median alignment residual, which
# vl's median follows, falls (0.121 -> 0.103 m). `vl-build --dataset
# out/data/kitti-07/dataset.yaml --align
# survey-gt --frame-step 1 --sift-contrast 0.02 --seed N` for N = 0 to 3
# (vl-bench builds with 0), localized and scored as in
# localizer/tools/localize/README.md, gives medians 0.119, 0.122, 0.113 and
# 0.120 m; at 0.04, 0.142, 0.128, 0.152 and 0.135 m; at 0.02 with --window 10,
# 0.129, 0.139 and 0.127 m (N = 0 to 2). It is not vl-build's default because
# the synthetic street loses by it: vl-synth --world street --seed 1, built
# with --frame-step 10 --window 300 and localized offline, gives same-day
# 0.032 -> 0.036 m and different-day 0.056 -> 0.063 m at 0.02.
# COLMAP's own figures move from run to run of this scenario: two runs of the
# same peer gave medians 0.108 and 0.125 m, p95 1.31 and 24.1 m
# (reports/baseline/kitti/ holds the second). COLMAP's matching is not
# repeatable, though --random_seed is fixed: its sequential_matcher, run twice
# on one copy each of the peer's database (DIR/cache/peer/*/database.db, its
# matches and two_view_geometries deleted) with --SiftMatching.use_gpu 0
# --SiftMatching.num_threads 1 --SequentialMatching.overlap 5, stores other
# raw match counts for 383 of the 446 pairs (`select pair_id, rows from
# matches`); with 2 threads, 403 of 446.
name: kitti
datasets:
  - name: kitti-07
    manifest: ../out/data/kitti-07/dataset.yaml
build: {frame_step: 1, window: 0, align: survey-gt, sift_contrast: 0.02}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
  gate: [joint, per-component]  # both filter gates, side by side (gate.yaml)
methods: [vl, colmap]
expect:
  - {dataset: kitti-07, query: query, median_m: 0.25, coverage: 0.95,
     peer_median_ratio: 1.2, peer_time_ratio: 0.1}
