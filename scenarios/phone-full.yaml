# The phone scenario (phone.yaml) at full size: the default street, 1280x720
# at 30 fps, a survey of about 40 s and queries of 35 to 45 s, where phone.yaml
# runs the quick street. Its builds map every 3rd of about 1200 survey frames
# with the 300-frame window (about 35,000 pairs), which takes COLMAP's mapper
# tens of minutes per model on 2 cores; real-time figures need a machine with
# nothing else running.
#   vl-bench scenarios/phone-full.yaml --out out/bench/phone-full
name: phone-full
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: false}
    queries: [same-day, different-day]
  - name: phone-calibrated
    synthetic: {world: street, seed: 1, quick: false, phone: true,
                import: calibration, rolling_shutter_s: 0.030}
  - name: phone-self-calibrated
    synthetic: {world: street, seed: 1, quick: false, phone: true,
                import: self-calibration, rolling_shutter_s: 0.030}
# Every 3rd survey frame: self-calibration needs more views than every 10th
# gives.
build: {frame_step: 3, window: 300, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline, realtime]
# The phone targets, on both imports and in both modes: different-day median
# <= 0.30 m and >= 95 % of ground-truth frames with a pose; same-day median
# <= 1.5x the clean street's same-day median in the same mode and run of this
# scenario (relative_to).
expect:
  - {dataset: phone-calibrated, query: same-day, relative_to: street,
     median_m: 1.5}
  - {dataset: phone-calibrated, coverage: 0.95}
  - {dataset: phone-calibrated, query: different-day, median_m: 0.30}
  - {dataset: phone-self-calibrated, query: same-day, relative_to: street,
     median_m: 1.5}
  - {dataset: phone-self-calibrated, coverage: 0.95}
  - {dataset: phone-self-calibrated, query: different-day, median_m: 0.30}
