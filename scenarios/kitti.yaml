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
# Three build settings differ from vl-build's defaults:
# - Self-calibration (refine_intrinsics: vl-build --refine-intrinsics,
#   vl-localize --model-camera; the COLMAP peer's mapper refines its camera
#   too). KITTI's rectified frames keep some radial distortion: the mapper
#   finds k1 0.020, k2 -0.007 and a focal length 0.8% below calib.txt's.
#   With calib.txt's PINHOLE camera held fixed, vl's and COLMAP's maps both
#   bend where the car turns, the same way: against the ground truth, the
#   stretch of the first 4 s is 24% too small and that of the last 4 s 8%
#   too large, the model's alignment rms is 0.54 m against a median of
#   0.10 m, and the query's p95 is 1.27 m (vl; COLMAP 1.31 m). Self-
#   calibrated, the stretches' scales are within 4% and vl's median and p95
#   fall from 0.119 and 1.27 m to 0.085 and 0.23 m (seed 0; seeds 1 to 3 give
#   0.081-0.082 and 0.22-0.23 m): `vl-build --dataset
#   out/data/kitti-07/dataset.yaml --align survey-gt --frame-step 1
#   --sift-contrast 0.02 --refine-intrinsics --seed N`, localized with
#   `vl-localize ... --model-camera` and scored with `vl-eval
#   out/data/kitti-07/query_gt.txt T.txt --align none`. With COLMAP's
#   matching ratio and more points (--ratio 0.8 --sift-contrast 0.01) the
#   same commands give 0.075 and 0.16 m.
# - The matching window is vl-build's own (window: 0, 10 s of video and 14 m
#   of travel). Wider windows did not help: --window-m 30 gave a median of
#   0.152 m with the fixed camera.
# - The survey's SIFT contrast threshold is 0.02, as much as COLMAP's
#   extractor detects, instead of OpenCV's 0.04: the map gains points (7685
#   -> 10842 at seed 0, self-calibrated); the median moves from 0.087 to
#   0.085 m (with the fixed camera, 0.142 -> 0.119 m). It is not vl-build's
#   default because the synthetic street loses by it: vl-synth --world street
#   --seed 1, built with --frame-step 10 --window 300 and localized offline,
#   gives same-day 0.032 -> 0.036 m and different-day 0.056 -> 0.063 m at
#   0.02.
# COLMAP's own figures move from run to run of this scenario: runs of the
# same peer with the fixed camera gave medians 0.108, 0.117 and 0.125 m, p95
# 1.31, 1.31 and 24.1 m; self-calibrated, one run's map came out bent
# (alignment rms 7.1 m; median 0.195 m, p95 17 m) and another's did not
# (median 0.075 m, p95 0.15 m, ahead of vl's 0.085 and 0.23 m; the bound on
# peer_median_ratio below holds at that run's 1.13). COLMAP's matching is not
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
build: {frame_step: 1, window: 0, align: survey-gt, sift_contrast: 0.02,
        refine_intrinsics: true}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
  gate: [joint, per-component]  # both filter gates, side by side (gate.yaml)
methods: [vl, colmap]
expect:
  - {dataset: kitti-07, query: query, median_m: 0.15, p95_m: 0.4,
     coverage: 0.95, peer_median_ratio: 1.2, peer_time_ratio: 0.1}
