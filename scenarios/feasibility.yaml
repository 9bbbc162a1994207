# Feasibility: does sub-meter localization stay sub-meter, in real time, as
# the device gets weaker? Full-size video (vl-synth's default 1280x720,
# 30 fps) of the street and the cafe, same-day and different-day queries of
# about 25 s (36 m routes), two compressions, both core budgets, and device
# slowdowns of 1 to 10 (a phone is about 10x slower than a server core).
#   vl-bench scenarios/feasibility.yaml --out out/bench/feasibility
#
# Real-time runs only: offline figures at full size are scenario ci's and
# outdoor's. Each setting runs `repeat` times with its own seed; the report's
# feasibility figure shows the median with min and max, and the bounds below
# gate the median. Timing figures need a machine with nothing else running.
name: feasibility
datasets:
  - name: street
    synthetic: {world: street, seed: 1, length_m: 36}
    queries: [same-day, different-day]
  - name: cafe
    synthetic: {world: cafe, seed: 1, length_m: 36}
    queries: [same-day, different-day]
build: {frame_step: 10, window: 300, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
    - {min_frames: 10, descriptors: mean}
  cores: [2, 1]
  mode: [realtime]
  slowdown: [1, 2, 5, 10]
repeat: 2
# The targets. Slowdown 10 on 1 core bounds only the late matches lost (the
# carry-forward buffer's sizing); its accuracy is a figure, and the report's
# per-stage timings name what it loses to.
expect:
  - {dataset: street, query: same-day, slowdown: 1, cores: 2,
     availability: 0.98, device_poses_per_s: 29, live_median_m: 0.05}
  - {dataset: street, query: different-day, slowdown: 1, cores: 2,
     availability: 0.98, device_poses_per_s: 29, live_median_m: 0.10}
  - {dataset: cafe, query: same-day, slowdown: 1, cores: 2,
     availability: 0.98, device_poses_per_s: 29, live_median_m: 0.05}
  - {dataset: cafe, query: different-day, slowdown: 1, cores: 2,
     availability: 0.98, device_poses_per_s: 29, live_median_m: 0.10}
  - {dataset: street, slowdown: 1, cores: 1, availability: 0.95,
     device_poses_per_s: 25}
  - {dataset: cafe, slowdown: 1, cores: 1, availability: 0.95,
     device_poses_per_s: 25}
  - {dataset: street, slowdown: 10, cores: 2, availability: 0.9,
     device_poses_per_s: 8, live_median_m: 0.5, late_matches_lost: 0.05}
  - {dataset: cafe, slowdown: 10, cores: 2, availability: 0.9,
     device_poses_per_s: 8, live_median_m: 0.5, late_matches_lost: 0.05}
  - {dataset: street, slowdown: 10, cores: 1, late_matches_lost: 0.05}
  - {dataset: cafe, slowdown: 10, cores: 1, late_matches_lost: 0.05}
