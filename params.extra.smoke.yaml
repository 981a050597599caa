# The small profile's extra blocks (make smoke): params.extra.yaml's shape on params.smoke.yaml's seeds 0-1.
grid: maddpg
grid_machine: {cpu: whichever ran make smoke, vector_capability: see the blocks}
plan:
  runs: 4
  comparisons:
    - {treated: prey_online, baseline: prey, better: higher}
    - {treated: prey, baseline: normal, better: higher}
  delta: 500
  alpha: 0.05
# Stage history_probe on the small profile (params.extra.yaml's has the real settings).
history_probe: {config: normal, episodes: 10, fit_steps: 50, histories: [1, 2]}
blocks:
  prey_online_02_03: {config: prey_online, seeds: [2, 3]}
  prey_02_03: {config: prey, seeds: [2, 3]}
  normal_02_03: {config: normal, seeds: [2, 3]}
