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
# speed) COLMAP's map of the first metres comes out distorted. The method
# `colmap` also localizes the query with COLMAP's own tools on the same survey
# frames (scenarios/README.md), so the bounds compare vl with COLMAP in one
# run. Trajectories of other systems are scored beside them with a file
# method, e.g. `{name: orb-slam3, file: "../out/orb/{dataset}-{query}.txt"}`
# (TUM; `format: kitti` with `times:` for KITTI pose files).
# Each run's page marks both methods' tail frames (above their own p95);
# scenarios/kitti-priors.yaml builds the model with survey priors.
# The other build settings, and why:
# - Self-calibration (refine_intrinsics: vl-build --refine-intrinsics,
#   vl-localize --model-camera; the COLMAP peer's mapper refines its camera
#   too). KITTI's rectified frames keep some radial distortion: the mapper
#   finds k1 about 0.02, k2 about -0.008 and a focal length 0.5-0.8% below
#   calib.txt's. With calib.txt's PINHOLE camera held fixed, vl's and
#   COLMAP's maps both bend where the car turns, the same way: the stretch of
#   the first 4 s comes out 24% too small against the ground truth, that of
#   the last 4 s 8% too large, and the query's p95 is 1.27 m (vl; COLMAP
#   1.31 m). Self-calibrated, the stretches' scales are within 4%.
# - The survey's SIFT contrast threshold 0.01 instead of OpenCV's 0.04, and
#   the ratio test 0.8 (COLMAP's) instead of the reference work's 0.7: the
#   map has more points and longer tracks. Neither is vl-build's default: on
#   the synthetic street (vl-synth --world street --seed 1, built with
#   --frame-step 10 --window 300, localized offline) a contrast of 0.02 makes
#   same-day 0.032 -> 0.036 m and different-day 0.056 -> 0.063 m.
# - The matching window is vl-build's own (window: 0, 10 s of video and 14 m
#   of travel); wider windows (--window-m 30) did not help.
# What each setting does alone (seed 0; vl is deterministic offline):
#   vl-build --dataset out/data/kitti-07/dataset.yaml --align survey-gt
#     --frame-step 1 --refine-intrinsics --sift-contrast C [--ratio R] --out M
#   vl-localize --model M --dataset out/data/kitti-07/dataset.yaml
#     --query query --model-camera --out T.txt
#   vl-eval out/data/kitti-07/query_gt.txt T.txt --align none
# gives medians of 0.085 m at C 0.02, 0.079 m at C 0.02 and R 0.8, and
# 0.075 m at C 0.01 and R 0.8 (this scenario's model).
# The query's errors follow the map's own shape error along the route (its
# frames.csv: raw PnP and filtered errors rise and fall together, largest
# at both ends of the route), so the tails are the monocular map's, and
# priors remove them (kitti-priors.yaml).
# COLMAP's own figures move from run to run of this scenario, its map bent in
# some runs and not in others: its matching is not repeatable, though
# --random_seed is fixed. Its sequential_matcher, run twice on one copy each
# of the peer's database (DIR/cache/peer/*/database.db, its matches and
# two_view_geometries deleted) with --SiftMatching.use_gpu 0
# --SiftMatching.num_threads 1 --SequentialMatching.overlap 5, stores other
# raw match counts for 383 of the 446 pairs (`select pair_id, rows from
# matches`); with 2 threads, 403 of 446. So the peer runs three times, each
# map made afresh with its own --random_seed (peer_repeat: 3), and its run
# of the median median error stands for it; the report lists all three.
# COLMAP's maps that do not bend are more accurate than vl's here, so the
# bound on peer_median_ratio is above 1: it guards against vl falling
# further behind.
name: kitti
datasets:
  - name: kitti-07
    manifest: ../out/data/kitti-07/dataset.yaml
build: {frame_step: 1, window: 0, align: survey-gt, sift_contrast: 0.01,
        ratio: 0.8, refine_intrinsics: true}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
  gate: [joint, per-component]  # both filter gates, side by side (gate.yaml)
methods: [vl, colmap]
peer_repeat: 3
expect:
  - {dataset: kitti-07, query: query, median_m: 0.1, p95_m: 0.25,
     coverage: 0.95, peer_median_ratio: 1.3, peer_time_ratio: 0.1}
