# The small profile's extra blocks (make smoke): params.extra.yaml's shape on params.smoke.yaml's seeds 0-1.
grid: maddpg
blocks:
  prey_online_02_03: {config: prey_online, seeds: [2, 3]}
  prey_02_03: {config: prey, seeds: [2, 3]}
  normal_02_03: {config: normal, seeds: [2, 3]}
