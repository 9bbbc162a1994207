# Which pose a real-time run should publish: the filter's estimate at its
# frame's time, or that estimate predicted to the moment it is shown. The CI
# scenario's full-size street (1280x720, 30 fps, a 9 s query) on 2 cores, as
# fast as this machine and as a device 10 times slower, scored live.
#   vl-bench scenarios/publish-policy.yaml --out out/bench/publish-policy
# reports/baseline/publish-policy/results.json is a measured run; the
# default (RunOptions::publish) follows it.
name: publish-policy
datasets:
  - name: street-full
    synthetic: {world: street, seed: 1, length_m: 15}
    queries: [same-day]
sweep: {mode: [realtime], slowdown: [1, 10], publish: [estimate, predicted]}
repeat: 3
