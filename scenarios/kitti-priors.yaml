# KITTI odometry sequence 07 as kitti.yaml (its import, its survey and query,
# its build settings), the model adjusted with the survey's ground truth as
# priors at a survey-grade 5 cm (vl-build --priors survey-gt --prior-sigma-m
# 0.05): what priors do to the drift of a monocular map at its ends. Run it
# beside kitti.yaml, from the repository root:
#   vl-bench scenarios/kitti-priors.yaml --out out/bench/kitti-priors
# and compare its per-run page (trajectory and error over time) with
# kitti.yaml's.
name: kitti-priors
datasets:
  - name: kitti-07
    manifest: ../out/data/kitti-07/dataset.yaml
build: {frame_step: 1, window: 0, align: survey-gt, sift_contrast: 0.02,
        refine_intrinsics: true, priors: survey-gt, prior_sigma_m: 0.05}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
methods: [vl]
expect:
  - {dataset: kitti-07, query: query, p95_m: 0.5, coverage: 0.95}
