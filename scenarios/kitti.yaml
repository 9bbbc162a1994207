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
# vl's median follows the map's own drift, which moves with vl-build's
# kd-tree seed (--seed; vl-bench builds with 0) by more than the margin of
# peer_median_ratio: `vl-build --dataset out/data/kitti-07/dataset.yaml
# --align survey-gt --frame-step 1 --window 10 --seed N` for N = 0 to 3,
# localized and scored as in localizer/tools/localize/README.md, gives
# medians 0.142, 0.128, 0.152 and 0.135 m (p95 1.28-1.31 m; the models' own
# median alignment residuals 0.121, 0.105, 0.137 and 0.115 m) beside
# COLMAP's 0.113 m.
name: kitti
datasets:
  - name: kitti-07
    manifest: ../out/data/kitti-07/dataset.yaml
build: {frame_step: 1, window: 10, align: survey-gt}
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
