# Extra seeds of the maddpg grid, trained in blocks beside its committed runs (issue #35).
# The plan that fixed how many and why, before any trained: data/plan.md (N = 32 runs of each
# configuration: the grid's seeds 0-7 and these, 8-31). A block is one train_extra@<block> and one
# summary_extra@<block> stage (src/maddpgx/extra_runs.py); 4 seeds a block, so that one trains
# within a session on a 2-core box, two at a time.
grid: maddpg
# Which machine trained the grid's own runs (seeds 0-7; docs/determinism.md): the blocks record theirs.
grid_machine: {cpu: Intel Xeon, vector_capability: AVX512}
# The plan's reading (data/plan.md, fixed before the runs trained; stage extra_runs): N runs per
# configuration, each comparison's treated minus baseline per seed, read on both counts.
plan:
  runs: 32
  comparisons:
    - {treated: prey_online, baseline: prey, better: higher}  # C4 on the prey's side
    - {treated: prey, baseline: normal, better: higher}  # C1 on the prey's side
  delta: 500  # the equivalence bound, in episodes of 25,000
  alpha: 0.05
# Configurations beyond the grid's (issue #43), trained only as blocks; not `configs`, which dvc.yaml
# also reads from params.yaml. MADDPGX whose approximator reads the agent's last 3 observations, on
# either side, and the memory-only controls (plain MADDPG whose actor reads the same 3 observations).
# Why 3 and what is read: data/history_plan.md, fixed before they trained.
extra_configs:
  prey_history:
    predator: {algo: maddpg}
    prey: {algo: maddpgx, approximator: {history: 3}}
  pred_history:
    predator: {algo: maddpgx, approximator: {history: 3}}
    prey: {algo: maddpg}
  prey_memory:
    predator: {algo: maddpg}
    prey: {algo: maddpg, actor_history: 3}
  pred_memory:
    predator: {algo: maddpg, actor_history: 3}
    prey: {algo: maddpg}
# Issue #43's reading (data/history_plan.md; stage history): better is the prey's counts' direction
# for the variant's side (the prey's: higher; the predators': lower); touches the other way.
history_plan:
  runs: 32
  comparisons:
    - {treated: prey_history, baseline: prey, better: higher}
    - {treated: prey_history, baseline: normal, better: higher}
    - {treated: prey_history, baseline: prey_memory, better: higher}
    - {treated: pred_history, baseline: pred, better: lower}
    - {treated: pred_history, baseline: normal, better: lower}
    - {treated: pred_history, baseline: pred_memory, better: lower}
  delta: 500
  touches_delta: 0.25
  alpha: 0.05
# Stage history_probe: before the history runs train, would a history approximator predict the enemies
# better than the one-step one? Fresh approximators of each window fit on the final teams of `normal`.
history_probe: {config: normal, episodes: 200, fit_steps: 2000, histories: [1, 2, 3, 4]}
blocks:
  prey_online_08_11: {config: prey_online, seeds: [8, 9, 10, 11]}
  prey_online_12_15: {config: prey_online, seeds: [12, 13, 14, 15]}
  prey_online_16_19: {config: prey_online, seeds: [16, 17, 18, 19]}
  prey_online_20_23: {config: prey_online, seeds: [20, 21, 22, 23]}
  prey_online_24_27: {config: prey_online, seeds: [24, 25, 26, 27]}
  prey_online_28_31: {config: prey_online, seeds: [28, 29, 30, 31]}
  prey_08_11: {config: prey, seeds: [8, 9, 10, 11]}
  prey_12_15: {config: prey, seeds: [12, 13, 14, 15]}
  prey_16_19: {config: prey, seeds: [16, 17, 18, 19]}
  prey_20_23: {config: prey, seeds: [20, 21, 22, 23]}
  prey_24_27: {config: prey, seeds: [24, 25, 26, 27]}
  prey_28_31: {config: prey, seeds: [28, 29, 30, 31]}
  normal_08_11: {config: normal, seeds: [8, 9, 10, 11]}
  normal_12_15: {config: normal, seeds: [12, 13, 14, 15]}
  normal_16_19: {config: normal, seeds: [16, 17, 18, 19]}
  normal_20_23: {config: normal, seeds: [20, 21, 22, 23]}
  normal_24_27: {config: normal, seeds: [24, 25, 26, 27]}
  normal_28_31: {config: normal, seeds: [28, 29, 30, 31]}
  prey_history_00_03: {config: prey_history, seeds: [0, 1, 2, 3]}
  prey_memory_00_03: {config: prey_memory, seeds: [0, 1, 2, 3]}
  pred_history_00_03: {config: pred_history, seeds: [0, 1, 2, 3]}
  pred_memory_00_03: {config: pred_memory, seeds: [0, 1, 2, 3]}
  prey_history_04_07: {config: prey_history, seeds: [4, 5, 6, 7]}
  prey_memory_04_07: {config: prey_memory, seeds: [4, 5, 6, 7]}
  pred_history_04_07: {config: pred_history, seeds: [4, 5, 6, 7]}
  pred_memory_04_07: {config: pred_memory, seeds: [4, 5, 6, 7]}
  prey_history_08_11: {config: prey_history, seeds: [8, 9, 10, 11]}
  prey_memory_08_11: {config: prey_memory, seeds: [8, 9, 10, 11]}
  pred_08_11: {config: pred, seeds: [8, 9, 10, 11]}
  pred_history_08_11: {config: pred_history, seeds: [8, 9, 10, 11]}
  pred_memory_08_11: {config: pred_memory, seeds: [8, 9, 10, 11]}
  prey_history_12_15: {config: prey_history, seeds: [12, 13, 14, 15]}
  pred_history_12_15: {config: pred_history, seeds: [12, 13, 14, 15]}
  prey_memory_12_15: {config: prey_memory, seeds: [12, 13, 14, 15]}
  pred_memory_12_15: {config: pred_memory, seeds: [12, 13, 14, 15]}
  pred_12_15: {config: pred, seeds: [12, 13, 14, 15]}
  prey_memory_16_19: {config: prey_memory, seeds: [16, 17, 18, 19]}
  pred_memory_16_19: {config: pred_memory, seeds: [16, 17, 18, 19]}
  prey_history_16_19: {config: prey_history, seeds: [16, 17, 18, 19]}
  pred_history_16_19: {config: pred_history, seeds: [16, 17, 18, 19]}
  pred_16_19: {config: pred, seeds: [16, 17, 18, 19]}
  pred_history_20_23: {config: pred_history, seeds: [20, 21, 22, 23]}
  prey_history_20_23: {config: prey_history, seeds: [20, 21, 22, 23]}
  pred_20_23: {config: pred, seeds: [20, 21, 22, 23]}
  prey_memory_20_23: {config: prey_memory, seeds: [20, 21, 22, 23]}
  pred_memory_20_23: {config: pred_memory, seeds: [20, 21, 22, 23]}
  prey_history_24_27: {config: prey_history, seeds: [24, 25, 26, 27]}
  pred_history_24_27: {config: pred_history, seeds: [24, 25, 26, 27]}
  prey_memory_24_27: {config: prey_memory, seeds: [24, 25, 26, 27]}
  pred_memory_24_27: {config: pred_memory, seeds: [24, 25, 26, 27]}
  pred_24_27: {config: pred, seeds: [24, 25, 26, 27]}
  prey_history_28_31: {config: prey_history, seeds: [28, 29, 30, 31]}
  pred_history_28_31: {config: pred_history, seeds: [28, 29, 30, 31]}
  prey_memory_28_31: {config: prey_memory, seeds: [28, 29, 30, 31]}
  pred_memory_28_31: {config: pred_memory, seeds: [28, 29, 30, 31]}
  pred_28_31: {config: pred, seeds: [28, 29, 30, 31]}
