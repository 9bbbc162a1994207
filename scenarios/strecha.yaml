# Strecha multi-view sets (fountain-P11, Herz-Jesus-P8; ../shared/datasets/
# strecha): still photos without video order, evaluated leave-one-out: each
# image is localized (single-image: matching + RANSAC PnP, no tracking or
# filter) against a model built from the other images, and the folds are
# reported together as the query `leave-one-out`. Import them first, from the
# repository root, downscaled to 1024 px (the 3072x2048 originals build ~9x
# slower for no gain at this accuracy):
#   vl-data import strecha ../shared/datasets/strecha fountain-P11 --max-size 1024 --out out/data/strecha-fountain
#   vl-data import strecha ../shared/datasets/strecha Herz-Jesus-P8 --max-size 1024 --out out/data/strecha-herzjesu
# which write out/data/<name>/dataset.yaml (paths below are relative to this
# file; out/ is ignored by git). Then:
#   vl-bench scenarios/strecha.yaml --out out/bench/strecha
# The window (20 frames) exceeds the set sizes, so vl-build matches all pairs.
name: strecha
datasets:
  - name: fountain-P11
    manifest: ../out/data/strecha-fountain/dataset.yaml
    leave_one_out: true
  - name: herz-jesu-P8
    manifest: ../out/data/strecha-herzjesu/dataset.yaml
    leave_one_out: true
build: {frame_step: 1, window: 20, align: survey-gt}
sweep:
  compression:
    - {min_frames: 0, descriptors: all}
  cores: [2]
  mode: [offline]
expect:
  - {dataset: fountain-P11, median_m: 0.10, coverage: 1.0}
  - {dataset: herz-jesu-P8, median_m: 0.10, coverage: 1.0}
