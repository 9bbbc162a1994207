# A hand-held phone's recording of the quick street (vl-synth --phone: portrait
# video on a variable frame rate, lens distortion, rolling shutter, motion
# blur, auto-exposure, a phone's bit rate, GPS on its own clock) through
# vl-data import video, beside the clean street of the same route and seed.
#   vl-bench scenarios/phone.yaml --out out/bench/phone
# Two imports of the one recording: the camera from its calibration video
# (vl-calibrate's calibration), and self-calibration (the nominal camera.yaml
# a phone's metadata gives, refined by vl-build --refine-intrinsics, which
# vl-localize then uses). Both state the sensor's 30 ms rolling-shutter
# read-out (a data sheet's figure, not in the video's metadata), which
# vl-localize corrects tracked points for. Both are scored against vl-synth's
# exact truth.
name: phone
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: true}
    queries: [same-day, different-day]
  - name: phone-calibrated
    synthetic: {world: street, seed: 1, quick: true, phone: true,
                import: calibration, rolling_shutter_s: 0.030}
  - name: phone-self-calibrated
    synthetic: {world: street, seed: 1, quick: true, phone: true,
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
