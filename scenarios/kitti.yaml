# KITTI odometry sequence 07 (first 160 frames, ../shared/datasets/kitti).
# Import it first, from the repository root:
#   vl-data import kitti ../shared/datasets/kitti 07 --out out/data/kitti-07
# which writes out/data/kitti-07/dataset.yaml (the path below is relative to this
# file; out/ is ignored by git). Then:
#   vl-bench scenarios/kitti.yaml --out out/bench/kitti
# KITTI poses are relative to the first camera, so the model is aligned to
# the survey ground truth.
name: kitti
datasets:
  - name: kitti-07
    manifest: ../out/data/kitti-07/dataset.yaml
build: {frame_step: 2, window: 50, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
    - {min_frames: 3, descriptors: mean}
  cores: [2]
  mode: [offline]
