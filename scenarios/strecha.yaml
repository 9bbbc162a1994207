# Strecha multi-view sets (fountain-P11, Herz-Jesus-P8; ../shared/datasets/
# strecha): still photos, so every query is intermittent. Import them first,
# from the repository root:
#   vl-data import strecha ../shared/datasets/strecha fountain-P11 --out out/data/strecha-fountain
#   vl-data import strecha ../shared/datasets/strecha Herz-Jesus-P8 --out out/data/strecha-herzjesu
# which write out/data/<name>/dataset.yaml (paths below are relative to this
# file; out/ is ignored by git). Then:
#   vl-bench scenarios/strecha.yaml --out out/bench/strecha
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
