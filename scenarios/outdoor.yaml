# Outdoor: the synthetic street, all three query kinds, the compression
# settings of issue 6 and both core budgets, offline and real-time.
#   vl-bench scenarios/outdoor.yaml --out out/bench/outdoor
name: outdoor
datasets:
  - name: street
    synthetic: {world: street, seed: 1}
    queries: [same-day, different-day, marks]
build: {frame_step: 10, window: 300, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
    - {min_frames: 10, descriptors: all}
    - {min_frames: 10, descriptors: mean}
  cores: [2, 1]
  mode: [offline, realtime]
# The sub-metre target on the same-day query.
expect:
  - {dataset: street, query: same-day, median_m: 0.5, coverage: 0.9}
