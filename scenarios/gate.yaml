# The Kalman filter's two measurement gates side by side: joint (the 6-D
# innovation's Mahalanobis distance) against per-component (each of x, y, z,
# roll, pitch, yaw within gate_sigma of its own standard deviation, the
# reference design's test), on the street and the cafe, same-day and
# different-day, offline and real time; KITTI 07's pair is in kitti.yaml.
#   vl-bench scenarios/gate.yaml --out out/bench/gate
# The datasets and models are outdoor.yaml's and indoor.yaml's first
# compression, so a bench folder shared with them reuses their cache.
name: gate
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: true, length_m: 30}
    queries: [same-day, different-day]
  - name: cafe
    synthetic: {world: cafe, seed: 1, quick: true, length_m: 30}
    queries: [same-day, different-day]
build: {frame_step: 4, window: 100, align: survey-gt}
sweep:
  cores: [2]
  mode: [offline, realtime]
  gate: [joint, per-component]
