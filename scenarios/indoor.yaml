# Indoor: the synthetic cafe (all its queries).
#   vl-bench scenarios/indoor.yaml --out out/bench/indoor
name: indoor
datasets:
  - name: cafe
    synthetic: {world: cafe, seed: 1}
build: {frame_step: 10, window: 300, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
    - {min_frames: 10, descriptors: mean}
  cores: [2, 1]
  mode: [offline]
expect:
  - {dataset: cafe, median_m: 0.5, coverage: 0.8}
