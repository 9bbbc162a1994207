# An example vl-bench scenario, every key shown. Run it with
#   vl-bench scenarios/example.yaml --out out/bench/example
# The report compares every figure with a baseline: --baseline FILE, else
# reports/baseline/results.json if it is of this scenario (ci's), else
# reports/baseline/<name>/results.json (indoor/, outdoor/).
# Unknown keys and wrong types are errors naming the key and its line.

# Names the scenario in results and reports (one word). Required.
name: example

# Datasets to localize against, at least one. Each has a unique name and
# exactly one source:
#   synthetic: generated once by vl-synth and cached under DIR/cache/datasets/
#     world: street | cafe   (required)
#     seed: 1                (default 1)
#     quick: false           (default false: vl-synth --quick, a short dataset)
#     length_m: 0            (metres of route; default 0 = vl-synth's default)
#     size: "640x360"        (image size WxH; default: vl-synth's)
#     phone: false           (default false: vl-synth --phone, a phone's recording)
#     import: ""             (phone only: "" = vl-synth's own dataset.yaml;
#                             calibration = through vl-data import video with
#                             the camera from the calibration video;
#                             self-calibration = the same with the nominal
#                             camera.yaml, vl-build --refine-intrinsics and
#                             vl-localize --model-camera. Either imports the
#                             survey, same-day and different-day videos, the
#                             GPS track and vl-synth's exact ground truth.)
#     rolling_shutter_s: 0   (with import: the read-out the import states,
#                             vl-data import video --rolling-shutter-s;
#                             default 0: none stated)
#   manifest: path/to/dataset.yaml   (relative to this file)
# queries: the query names to run (default: all of the dataset's queries).
# sweep: this dataset's own axes, replacing those of the scenario's sweep
#   below that it lists (the others stay the scenario's); default: none.
datasets:
  - name: street
    synthetic: {world: street, seed: 1, quick: true}
    queries: [same-day, different-day, marks]
  - name: street-full
    synthetic: {world: street, seed: 1, length_m: 15}
    queries: [same-day]
    sweep: {mode: [realtime]}

# vl-build settings shared by every model (defaults shown). force: true passes
# --force, writing a model that fails vl-build's checks; priors: survey-gt
# passes --priors survey-gt (the survey's ground truth as priors for the bundle
# adjustment) and prior_sigma_m: S --prior-sigma-m S (kitti-priors.yaml).
# With align: "distance:A,B,METRES", orient: gps passes --orient gps (the
# dataset's survey track orients the scaled model on Earth, so that ground
# truth clicked at landmarks in ENU metres scores it); gps_offset: auto | S
# passes --gps-offset (default: the video's creation time, else the first
# fix). sift_contrast: C passes --sift-contrast C, the survey's SIFT contrast
# threshold, and ratio: R passes --ratio R, the ratio test of the survey's
# frame pairs (kitti.yaml). window: 0 leaves vl-build's default window (10 s
# of video and 14 m of travel) instead of a number of frames. refine_intrinsics:
# true is self-calibration: vl-build --refine-intrinsics, vl-localize
# --model-camera, and the COLMAP peer's mapper refining the camera too
# (kitti.yaml).
build: {frame_step: 10, window: 300, align: survey-gt, force: false,
        refine_intrinsics: false}

# Every combination of these lists is one run (defaults: one compression
# {min_frames: 0, descriptors: all}, cores [2], mode [offline]). A model is
# built once per dataset and compression. Datasets, models and runs are each
# cached under a key that hashes their command line, the tool's executable and
# their inputs, so they are redone when any of those changes (a run also with
# --rerun).
sweep:
  compression:            # vl-build --min-frames N --descriptors all|mean
                          # (min_frames 0 = keep every point = vl-build 1)
    - {min_frames: 0, descriptors: all}
    - {min_frames: 10, descriptors: all}
    - {min_frames: 10, descriptors: mean}
  cores: [2, 1]           # CPU cores per run (affinity, --threads, --cores)
  mode: [offline, realtime]   # realtime = vl-localize --realtime
  gate: [joint, per-component]  # vl-localize --gate (default: its default)
  # Real-time runs only: the emulated device is this many times slower
  # (vl-localize --slowdown; docs/realtime.md). Offline runs are made once.
  slowdown: [1, 10]
  # Real-time runs only: the pose published, vl-localize --publish
  # estimate|predicted (default: its default; docs/realtime.md).
  publish: [estimate, predicted]

# Real-time settings run this many times, repeat r with --seed r (default 1);
# the report shows min / median / max and the gate checks the median.
repeat: 1
# With the COLMAP peer (methods: [vl, colmap]), run it this many times, each
# map made afresh with the mapper's --random_seed 0 to N-1: COLMAP is not
# repeatable, and the run of the median median error stands for it
# (default 1; scenarios/README.md).
peer_repeat: 1

# Seconds: an estimated pose is paired with the ground-truth frame nearest in
# time within this tolerance (default 0.02).
max_dt_s: 0.02
# Score against the ground truth interpolated at each pose's time (position
# linear, rotation slerp) instead of its nearest sample (default false).
interpolate: false
# Fractions of ground-truth frames within each position threshold (metres)
# and within each [metres, degrees] bin of the long-term visual localization
# benchmark; each becomes an expect: key below (defaults shown).
thresholds_m: [0.25, 0.5, 1, 5]
bins: [[0.25, 2], [0.5, 5], [5, 10]]

# The CI gate: every run of `dataset` (and `query`, `mode`, `slowdown`,
# `cores`, if given) must meet every bound listed, else vl-bench exits 3
# naming the run, figure and shortfall; the repeats of a real-time setting
# are gated by their median.
# Upper bounds: median_m p68_m p90_m p95_m max_m rmse_m (metres, filtered
#   trajectory), raw_median_m raw_p95_m (metres, the unfiltered poses of the
#   diagnostics' raw_* columns),
#   rotation_median_deg rotation_p95_deg (degrees),
#   rpe_median_m (relative pose error of consecutive poses, metres),
#   rpe_m_per_m rpe_deg_per_m rpe_m_per_s rpe_deg_per_s (drift per metre and
#   per second travelled), jitter_median_m jitter_p95_m jitter_median_deg
#   (frame-to-frame change of the error; docs/evaluation.md).
# Lower bounds (fractions of ground-truth frames): coverage, within_0_25m,
#   within_0_5m, within_1m, within_5m, and the (metres, degrees) bins
#   bin_0_25m_2deg, bin_0_5m_5deg, bin_5m_10deg (named after thresholds_m
#   and bins).
# With a peer (peer: colmap), upper bounds on vl / peer ratios:
#   peer_median_ratio, peer_time_ratio.
# Real-time runs (docs/realtime.md): upper bounds live_median_m live_p95_m
#   (metres, the pose published by each ground-truth time), age_median_ms
#   age_p95_ms latency_median_ms (device milliseconds), late_matches_lost
#   (fraction of late matches lost); lower bounds availability (fraction of
#   ground-truth times with a published pose younger than 0.5 s) and
#   device_poses_per_s (poses per emulated device second).
# relative_to: DATASET (or {dataset, query, mode}) makes every bound of an
# entry a factor of the same figure of that dataset's run in the same
# setting and this run of the scenario: median_m: 1.5 is "at most 1.5 times
# its median"; a query or mode given there is used instead of the gated
# run's own.
expect:
  - {dataset: street, query: same-day, median_m: 0.15, coverage: 0.95}
  - {dataset: street, query: different-day, median_m: 8,
     relative_to: {dataset: street, query: same-day}}
