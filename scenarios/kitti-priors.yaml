# KITTI odometry sequence 07 as kitti.yaml (its import, its survey and query,
# its self-calibration), the model adjusted with the survey's ground truth as
# priors at a survey-grade 5 cm (vl-build --priors survey-gt --prior-sigma-m
# 0.05): what priors do to the drift of a monocular map at its ends. The
# survey keeps vl-build's ratio test (0.7) and a SIFT contrast of 0.02: with
# kitti.yaml's 0.8 and 0.01 the priors' model gives a p95 of 0.110 m instead
# of 0.078 m (median 0.045 against 0.042 m). Run it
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
