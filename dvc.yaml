# params -> train (per-episode Parquet reward log, final policies: git-kept) -> counts -> tables / claims /
#          plots -> report; policies -> crossplay -> report.
# Every train stage's outputs are committed to git (cache: false), so a fresh clone's `dvc repro` and
# `dvc status` see the trained grids as up to date (docs/durable-results.md).
# Each stage lists its own script and exactly the library modules it imports
# (tests/test_pipeline_deps.py checks this), so that editing a plot does not retrain.
vars:
  - params.extra.yaml  # its blocks: the train_extra@ stages
  - params.games.yaml:trained,extensions  # the games grid's trained configurations and their extensions:
    # the train_games@ and train_games_extension@ stages
  - params.paper.yaml:paper_runs,paper_extensions,entropy_block  # issue #62's committed runs and their
    # extensions: the train_paper@ and train_paper_extension@ stages, and what git keeps of each
stages:
  train:
    foreach: ${configs}
    do:
      cmd: python stages/train.py --config ${key}
      deps:
        - stages/train.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - configs.${key}
        - train.episodes
        - train.seeds
        - train.lr
        - train.gamma
        - train.tau
        - train.batch_size
        - train.hidden
        - train.buffer_size
        - train.update_every
        - train.warmup_steps
        - train.grad_clip
        - train.logits_l2
        - train.explore
        - train.noise_std
        - train.noise
        - train.ou_theta
        - train.device
        - train.target_update
        - env
      outs:
        - data/summary/episodes/${key}.parquet:
            cache: false
        - data/summary/policies/${key}.pt:
            cache: false

  # The maddpg grid's params: params.yaml with original MADDPG's recipe (src/maddpgx/grids.py).
  grid_params:
    cmd: python stages/grid_params.py
    deps:
      - stages/grid_params.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/grids.py
      - src/maddpgx/params_files.py
      - params.yaml
    outs:
      - params.maddpg.yaml:
          cache: false

  # The maddpg grid (issue #20): the same stage script on params.maddpg.yaml, into data/maddpg/summary.
  train_maddpg:
    foreach: ${configs}
    do:
      cmd: python stages/train.py --params params.maddpg.yaml --config ${key} --out-dir data/maddpg/summary --checkpoints-dir data/maddpg/checkpoints
      deps:
        - stages/train.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - params.maddpg.yaml:
            - configs.${key}
            - train.episodes
            - train.seeds
            - train.lr
            - train.gamma
            - train.tau
            - train.batch_size
            - train.hidden
            - train.buffer_size
            - train.update_every
            - train.warmup_steps
            - train.grad_clip
            - train.logits_l2
            - train.explore
            - train.noise_std
            - train.noise
            - train.ou_theta
            - train.device
            - train.target_update
            - env
      outs:
        - data/maddpg/summary/episodes/${key}.parquet:
            cache: false
        - data/maddpg/summary/policies/${key}.pt:
            cache: false

  # Extra seeds of a grid (issue #35; params.extra.yaml, src/maddpgx/extra_runs.py): one params file
  # per block, the grid's with the block's seeds; each block trains with the same stage script, into
  # data/extra/summary/<block> (what git keeps: its episodes, policies and which machine trained it).
  extra_params:
    cmd: python stages/extra_params.py
    deps:
      - stages/extra_params.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/grids.py
      - src/maddpgx/params_files.py
      - params.extra.yaml
      - params.maddpg.yaml
    outs:
      - data/extra/params:
          cache: false

  # Issue #42: the grid's recipe on each MPE game of params.games.yaml, one params file per game
  # (data/games/params/<game>.yaml), for `python stages/train.py --params ... --config ...`.
  games_params:
    cmd: python stages/games_params.py
    deps:
      - stages/games_params.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/params_files.py
      - params.games.yaml
      - params.maddpg.yaml
    outs:
      - data/games/params:
          cache: false

  # The one-team games' params (issue #61): params.maddpg.yaml's recipe on each game of params.teams.yaml.
  team_params:
    cmd: python stages/team_params.py
    deps:
      - stages/team_params.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/params_files.py
      - params.teams.yaml
      - params.maddpg.yaml
    outs:
      - data/teams/params:
          cache: false

  train_extra:
    foreach: ${blocks}
    do:
      cmd:
        - python stages/train.py --params data/extra/params/${key}.yaml --config ${item.config} --out-dir data/extra/summary/${key} --checkpoints-dir data/extra/${key}/checkpoints
        - python stages/record_machine.py --out data/extra/summary/${key}/machine.json
      deps:
        - stages/train.py
        - stages/record_machine.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/machine.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - data/extra/params/${key}.yaml:
            - configs.${item.config}
            - train.episodes
            - train.seeds
            - train.lr
            - train.gamma
            - train.tau
            - train.batch_size
            - train.hidden
            - train.buffer_size
            - train.update_every
            - train.warmup_steps
            - train.grad_clip
            - train.logits_l2
            - train.explore
            - train.noise_std
            - train.noise
            - train.ou_theta
            - train.device
            - train.target_update
            - env
      outs:
        - data/extra/summary/${key}/episodes/${item.config}.parquet:
            cache: false
        - data/extra/summary/${key}/policies/${item.config}.pt:
            cache: false
        - data/extra/summary/${key}/machine.json:
            cache: false

  # Issue #62: the MADDPG paper's setup (data/paper_plan.md) on each game of params.paper.yaml, and each
  # screen's one departure from it (data/paper/params/<game>-<setup>.yaml).
  paper_params:
    cmd: python stages/paper_params.py
    deps:
      - stages/paper_params.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/chance_runs.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/paper_params.py
      - src/maddpgx/params_files.py
      - params.paper.yaml
      - params.maddpg.yaml
    outs:
      - data/paper/params:
          cache: false
      - data/paper/chance_runs.yaml:
          cache: false

  # Issue #51's games grid (data/games_plan.md): one stage a trained configuration of a game, listed in
  # params.games.yaml's `trained` once its outputs are committed (so a fresh clone trains nothing).
  train_games:
    foreach: ${trained}
    do:
      cmd:
        - python stages/train.py --params data/games/params/${item.game}.yaml --config ${item.config} --out-dir data/games/summary/${item.game} --checkpoints-dir data/games/checkpoints/${item.game}
        - python stages/record_machine.py --out data/games/summary/${item.game}/machine/${item.config}.json
      deps:
        - stages/train.py
        - stages/record_machine.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/machine.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - data/games/params/${item.game}.yaml:
            - configs.${item.config}
            - train.episodes
            - train.seeds
            - train.lr
            - train.gamma
            - train.tau
            - train.batch_size
            - train.hidden
            - train.buffer_size
            - train.update_every
            - train.warmup_steps
            - train.grad_clip
            - train.logits_l2
            - train.explore
            - train.noise_std
            - train.noise
            - train.ou_theta
            - train.device
            - train.target_update
            - env
      outs:
        - data/games/summary/${item.game}/episodes/${item.config}.parquet:
            cache: false
        - data/games/summary/${item.game}/policies/${item.config}.pt:
            cache: false
        - data/games/summary/${item.game}/machine/${item.config}.json:
            cache: false

  # Issue #62's grid and screens (data/paper_plan.md): one stage a run, listed in params.paper.yaml's
  # `paper_runs` once its outputs are committed (so a fresh clone trains nothing).
  train_paper:
    foreach: ${paper_runs}
    do:
      cmd:
        - python stages/train.py --params data/paper/params/${item.game}-${item.setup}.yaml --config ${item.config} --out-dir data/paper/full/${item.game}-${item.setup} --checkpoints-dir data/paper/checkpoints/${item.game}-${item.setup}
        - python stages/compact_run.py --config ${item.config} --full-dir data/paper/full/${item.game}-${item.setup} --entropy-block ${entropy_block} --out-dir data/paper/summary/${item.game}-${item.setup}
        - python stages/record_machine.py --out data/paper/summary/${item.game}-${item.setup}/machine/${item.config}.json
      deps:
        - stages/train.py
        - stages/compact_run.py
        - stages/record_machine.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/compact.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/machine.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - data/paper/params/${item.game}-${item.setup}.yaml:
            - configs.${item.config}
            - train.episodes
            - train.seeds
            - train.lr
            - train.gamma
            - train.tau
            - train.batch_size
            - train.hidden
            - train.buffer_size
            - train.update_every
            - train.warmup_steps
            - train.grad_clip
            - train.logits_l2
            - train.explore
            - train.noise_std
            - train.noise
            - train.ou_theta
            - train.device
            - train.target_update
            - env
        - params.paper.yaml:
            - entropy_block
      outs:
        - data/paper/summary/${item.game}-${item.setup}/episodes/${item.config}.parquet:
            cache: false
        - data/paper/summary/${item.game}-${item.setup}/policies/${item.config}.pt:
            cache: false
        - data/paper/summary/${item.game}-${item.setup}/machine/${item.config}.json:
            cache: false

  # Issue #62's evaluation of each committed paper run (data/paper_plan.md): the stochastic episodes (primary),
  # greedy play and the training window, every seed's plan measures.
  paper_eval:
    foreach: ${paper_runs}
    do:
      cmd: python stages/paper_eval.py --run ${key}
      deps:
        - stages/paper_eval.py
        - src/maddpgx/__init__.py
        - src/maddpgx/analysis/__init__.py
        - src/maddpgx/analysis/measures.py
        - src/maddpgx/analysis/paper_values.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/compact.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/games_params.py
        - src/maddpgx/grids.py
        - src/maddpgx/logs.py
        - src/maddpgx/paper_params.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/greedy.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/rollout.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
        - data/paper/summary/${item.game}-${item.setup}/policies/${item.config}.pt
        - data/paper/summary/${item.game}-${item.setup}/episodes/${item.config}.parquet
      params:
        - params.paper.yaml:
            - plan.stochastic_episodes
            - plan.greedy_episodes
            - plan.window
        - data/paper/params/${item.game}-${item.setup}.yaml:
            - configs.${item.config}
            - env
            - train.hidden
      outs:
        - data/paper/eval/${key}.csv:
            cache: false

  # More seeds of a committed paper run (params.paper.yaml: paper_extensions; the plan's internal pilot).
  train_paper_extension:
    foreach: ${paper_extensions}
    do:
      cmd:
        - python stages/train.py --params data/paper/params/${item.game}-${item.setup}-seeds${item.first}-${item.last}.yaml --config ${item.config} --out-dir data/paper/full/${item.game}-${item.setup}/seeds${item.first}-${item.last} --checkpoints-dir data/paper/checkpoints/${item.game}-${item.setup}/seeds${item.first}-${item.last}
        - python stages/compact_run.py --config ${item.config} --full-dir data/paper/full/${item.game}-${item.setup}/seeds${item.first}-${item.last} --entropy-block ${entropy_block} --out-dir data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}
        - python stages/record_machine.py --out data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}/machine/${item.config}.json
      deps:
        - stages/train.py
        - stages/compact_run.py
        - stages/record_machine.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/compact.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/machine.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - data/paper/params/${item.game}-${item.setup}-seeds${item.first}-${item.last}.yaml:
            - configs.${item.config}
            - train.episodes
            - train.seeds
            - train.lr
            - train.gamma
            - train.tau
            - train.batch_size
            - train.hidden
            - train.buffer_size
            - train.update_every
            - train.warmup_steps
            - train.grad_clip
            - train.logits_l2
            - train.explore
            - train.noise_std
            - train.noise
            - train.ou_theta
            - train.device
            - train.target_update
            - env
        - params.paper.yaml:
            - entropy_block
      outs:
        - data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}/episodes/${item.config}.parquet:
            cache: false
        - data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}/policies/${item.config}.pt:
            cache: false
        - data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}/machine/${item.config}.json:
            cache: false

  paper_eval_extension:
    foreach: ${paper_extensions}
    do:
      cmd: python stages/paper_eval.py --run ${key}
      deps:
        - stages/paper_eval.py
        - src/maddpgx/__init__.py
        - src/maddpgx/analysis/__init__.py
        - src/maddpgx/analysis/measures.py
        - src/maddpgx/analysis/paper_values.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/compact.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/games_params.py
        - src/maddpgx/grids.py
        - src/maddpgx/logs.py
        - src/maddpgx/paper_params.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/greedy.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/rollout.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
        - data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}/policies/${item.config}.pt
        - data/paper/summary/${item.game}-${item.setup}/seeds${item.first}-${item.last}/episodes/${item.config}.parquet
      params:
        - params.paper.yaml:
            - plan.stochastic_episodes
            - plan.greedy_episodes
            - plan.window
        - data/paper/params/${item.game}-${item.setup}-seeds${item.first}-${item.last}.yaml:
            - configs.${item.config}
            - env
            - train.hidden
      outs:
        - data/paper/eval/${key}.csv:
            cache: false

  # More seeds of a trained games configuration (params.games.yaml: extensions; the plan's internal pilot).
  train_games_extension:
    foreach: ${extensions}
    do:
      cmd:
        - python stages/train.py --params data/games/params/${item.game}-seeds${item.first}-${item.last}.yaml --config ${item.config} --out-dir data/games/summary/${item.game}/seeds${item.first}-${item.last} --checkpoints-dir data/games/checkpoints/${item.game}/seeds${item.first}-${item.last}
        - python stages/record_machine.py --out data/games/summary/${item.game}/seeds${item.first}-${item.last}/machine/${item.config}.json
      deps:
        - stages/train.py
        - stages/record_machine.py
        - src/maddpgx/__init__.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/logs.py
        - src/maddpgx/machine.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
      params:
        - data/games/params/${item.game}-seeds${item.first}-${item.last}.yaml:
            - configs.${item.config}
            - train.episodes
            - train.seeds
            - train.lr
            - train.gamma
            - train.tau
            - train.batch_size
            - train.hidden
            - train.buffer_size
            - train.update_every
            - train.warmup_steps
            - train.grad_clip
            - train.logits_l2
            - train.explore
            - train.noise_std
            - train.noise
            - train.ou_theta
            - train.device
            - train.target_update
            - env
      outs:
        - data/games/summary/${item.game}/seeds${item.first}-${item.last}/episodes/${item.config}.parquet:
            cache: false
        - data/games/summary/${item.game}/seeds${item.first}-${item.last}/policies/${item.config}.pt:
            cache: false
        - data/games/summary/${item.game}/seeds${item.first}-${item.last}/machine/${item.config}.json:
            cache: false

  # The extra runs read by the plan fixed before they trained (issue #35; data/plan.md).
  extra_runs:
    cmd: python stages/extra_runs.py
    deps:
      - stages/extra_runs.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/extra_runs.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - params.extra.yaml
      - params.maddpg.yaml
      - data/plan.md
      - data/extra/findings.md
      - data/maddpg/summary/episodes
      - data/extra/summary
    outs:
      - reports/extra_runs.md:
          cache: false
      - reports/extra_counts.csv:
          cache: false
      - reports/extra_readings.csv:
          cache: false
      - reports/extra_runs.png:
          cache: false

  counts:
    cmd: python stages/counts.py
    deps:
      - stages/counts.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/outcomes.py
      - src/maddpgx/summary.py
      - data/summary/episodes
    params:
      - configs
    outs:
      - reports/counts.csv:
          cache: false
      - reports/outcomes.md:
          cache: false
    metrics:
      - reports/metrics:
          cache: false

  counts_maddpg:
    cmd: python stages/counts.py --params params.maddpg.yaml --episodes-dir data/maddpg/summary/episodes --out-dir reports/maddpg
    deps:
      - stages/counts.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/outcomes.py
      - src/maddpgx/summary.py
      - data/maddpg/summary/episodes
    params:
      - params.maddpg.yaml:
          - configs
    outs:
      - reports/maddpg/counts.csv:
          cache: false
      - reports/maddpg/outcomes.md:
          cache: false
    metrics:
      - reports/maddpg/metrics:
          cache: false

  tables:
    cmd: python stages/tables.py
    deps:
      - stages/tables.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/tables.py
      - data/paper/tables.csv
      - reports/counts.csv
    params:
      - report
      - train.seeds
    outs:
      - reports/tables:
          cache: false

  claims:
    cmd: python stages/claims.py
    deps:
      - stages/claims.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/claims.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/claims.py
      - data/paper/tables.csv
      - reports/counts.csv
    params:
      - report
      - train.seeds
    outs:
      - reports/claims.md:
          cache: false
      - reports/claims.json:
          cache: false

  plots:
    cmd: python stages/plots.py
    deps:
      - stages/plots.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/summary/episodes
      - data/summary/policies
      - data/paper/tables.csv
      - reports/counts.csv
    params:
      - report
      - env
      - train
      - configs
    outs:
      - reports/figures:
          cache: false
    plots:
      - reports/curves:
          cache: false
          x: episode
          y: prey_reward
          title: Prey reward (rolling mean, mean over seeds), one line per configuration

  crossplay:
    cmd: python stages/crossplay.py
    deps:
      - stages/crossplay.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/crossplay.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/summary/policies
    params:
      - crossplay
      - report.bootstrap_resamples
      - report.bootstrap_seed
      - env
      - train
      - configs
    outs:
      - reports/crossplay.csv:
          cache: false
      - reports/crossplay.md:
          cache: false
      - reports/crossplay.png:
          cache: false

  crossplay_grids:
    cmd: python stages/crossplay_grids.py
    deps:
      - stages/crossplay_grids.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/crossplay.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/summary/policies
      - data/maddpg/summary/policies
    params:
      - crossplay
      - report.bootstrap_resamples
      - report.bootstrap_seed
      - env
      - train
      - configs
      - params.maddpg.yaml:
          - train
          - configs
    outs:
      - reports/grids_crossplay.csv:
          cache: false
      - reports/grids_crossplay.md:
          cache: false
      - reports/grids_crossplay.png:
          cache: false

  # Why MADDPGX does not beat MADDPG (#36): does the approximator predict, does the actor use it?
  approximator:
    cmd: python stages/approximator.py
    deps:
      - stages/approximator.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/games.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/probe.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/approximator.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/approximator/findings.md
      - data/summary/policies
      - data/maddpg/summary/policies
      - params.extra.yaml
      - data/extra/params
      - data/extra/summary
    params:
      - crossplay
      - report.bootstrap_resamples
      - report.bootstrap_seed
      - env
      - train
      - configs
      - params.maddpg.yaml:
          - env
          - train
          - configs
    outs:
      - reports/approximator.md:
          cache: false
      - reports/approximator.png:
          cache: false
      - reports/approximator_quality.csv:
          cache: false
      - reports/approximator_use.csv:
          cache: false

  # Issue #43: before the history runs train, would a history approximator predict better?
  history_probe:
    cmd: python stages/history_probe.py
    deps:
      - stages/history_probe.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/history_probe.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/maddpg/summary/policies
    params:
      - params.extra.yaml:
          - grid
          - history_probe
      - params.maddpg.yaml:
          - env
          - train
          - configs
          - crossplay.seed
    outs:
      - reports/history_probe.csv:
          cache: false

  # Issue #43's plan read on its runs (data/history_plan.md, fixed before they trained).
  history:
    cmd: python stages/history.py
    deps:
      - stages/history.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/history_probe.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/extra_runs.py
      - src/maddpgx/pages/history.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - params.extra.yaml
      - params.maddpg.yaml
      - data/history_plan.md
      - data/history/findings.md
      - data/maddpg/summary/episodes
      - data/extra/summary
      - reports/history_probe.csv
      - reports/approximator_quality.csv
      - reports/approximator_use.csv
    outs:
      - reports/history.md:
          cache: false
      - reports/history.png:
          cache: false
      - reports/history_measures.csv:
          cache: false
      - reports/history_readings.csv:
          cache: false



  # Issue #51's secondary window: greedy play of each trained configuration's final policies (and of the
  # grid runs the plan reads for a game), 1,000 episodes a run; their measures in git.
  games_greedy:
    foreach: ${trained}
    do:
      cmd: python stages/games_greedy.py --game ${item.game} --config ${item.config}
      deps:
        - stages/games_greedy.py
        - src/maddpgx/__init__.py
        - src/maddpgx/analysis/__init__.py
        - src/maddpgx/analysis/games.py
        - src/maddpgx/analysis/power.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/games_params.py
        - src/maddpgx/grids.py
        - src/maddpgx/logs.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/greedy.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/rollout.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
        - data/games/summary/${item.game}/policies/${item.config}.pt
      params:
        - params.games.yaml:
            - plan.greedy_episodes
            - plan.thresholds
        - data/games/params/${item.game}.yaml:
            - configs.${item.config}
            - env
            - train.hidden
      outs:
        - data/games/greedy/${key}.csv:
            cache: false

  games_greedy_extension:
    foreach: ${extensions}
    do:
      cmd: python stages/games_greedy.py --extension ${key}
      deps:
        - stages/games_greedy.py
        - src/maddpgx/__init__.py
        - src/maddpgx/analysis/__init__.py
        - src/maddpgx/analysis/games.py
        - src/maddpgx/analysis/power.py
        - src/maddpgx/atomic.py
        - src/maddpgx/cli.py
        - src/maddpgx/config.py
        - src/maddpgx/envs/__init__.py
        - src/maddpgx/envs/adversary.py
        - src/maddpgx/envs/base.py
        - src/maddpgx/envs/crypto.py
        - src/maddpgx/envs/mpe2_tag.py
        - src/maddpgx/envs/physics.py
        - src/maddpgx/envs/push.py
        - src/maddpgx/envs/reference.py
        - src/maddpgx/envs/speaker_listener.py
        - src/maddpgx/envs/spread.py
        - src/maddpgx/envs/tag.py
        - src/maddpgx/envs/world_comm.py
        - src/maddpgx/errors.py
        - src/maddpgx/games_params.py
        - src/maddpgx/grids.py
        - src/maddpgx/logs.py
        - src/maddpgx/rl/__init__.py
        - src/maddpgx/rl/approximator.py
        - src/maddpgx/rl/checkpoint.py
        - src/maddpgx/rl/greedy.py
        - src/maddpgx/rl/history.py
        - src/maddpgx/rl/learner.py
        - src/maddpgx/rl/networks.py
        - src/maddpgx/rl/replay.py
        - src/maddpgx/rl/rollout.py
        - src/maddpgx/rl/train.py
        - src/maddpgx/rng.py
        - src/maddpgx/summary.py
        - data/games/summary/${item.game}/seeds${item.first}-${item.last}/policies/${item.config}.pt
      params:
        - params.games.yaml:
            - plan.greedy_episodes
            - plan.thresholds
        - data/games/params/${item.game}-seeds${item.first}-${item.last}.yaml:
            - configs.${item.config}
            - env
            - train.hidden
      outs:
        - data/games/greedy/${key}.csv:
            cache: false

  games_greedy_grid:
    cmd: python stages/games_greedy.py --grid-runs
    deps:
      - stages/games_greedy.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/games.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/checkpoint.py
      - src/maddpgx/rl/greedy.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rl/train.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/maddpg/summary/policies/normal.pt
    params:
      - params.games.yaml:
          - plan.greedy_episodes
          - plan.thresholds
          - plan.grid_runs
      - data/games/params/simple_tag.yaml:
          - configs.maddpg
          - env
          - train.hidden
    outs:
      - data/games/greedy/simple_tag-maddpg.csv:
          cache: false


  # Issue #51: cross-play within each game, every trained one-step team against every other (not a reading).
  games_crossplay:
    cmd: python stages/games_crossplay.py
    deps:
      - stages/games_crossplay.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/checkpoint.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rl/train.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/games/params
      - data/games/summary
      - data/maddpg/summary/policies/normal.pt
    params:
      - params.games.yaml:
          - grid
          - grid_configs
          - trained
          - plan.grid_runs
          - crossplay
    outs:
      - reports/games_crossplay.csv:
          cache: false

  # Issue #51: #36's two links on every trained configuration with a MADDPGX side (maddpgx.analysis.probe).
  games_probe:
    cmd: python stages/games_probe.py
    deps:
      - stages/games_probe.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/games.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/probe.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/checkpoint.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rl/train.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/games/params
      - data/games/summary
    params:
      - params.games.yaml:
          - trained
          - extensions
          - probe
          - plan.thresholds
    outs:
      - reports/games_probe_quality.csv:
          cache: false
      - reports/games_probe_use.csv:
          cache: false

  # Issue #51: the games grid read by the plan fixed before its first run (data/games_plan.md).
  games:
    cmd: python stages/games.py
    deps:
      - stages/games.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/games.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/probe.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/approximator.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/games.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/games_plan.md
      - data/games/findings.md
      - data/games/summary
      - data/games/greedy
      - data/maddpg/summary/episodes/normal.parquet
      - reports/games_crossplay.csv
      - reports/games_probe_quality.csv
      - reports/games_probe_use.csv
      - params.extra.yaml
    params:
      - params.games.yaml:
          - grid
          - grid_configs
          - trained
          - plan
    outs:
      - reports/GAMES.md:
          cache: false
      - reports/games_measures.csv:
          cache: false
      - reports/games_readings.csv:
          cache: false
      - reports/games_greedy_readings.csv:
          cache: false
      - reports/games:
          cache: false
    metrics:
      - reports/games_metrics:
          cache: false

  # Issue #62's page (data/paper_plan.md): the MADDPG paper's figures beside ours, the readings, the screens
  # and the learning curves, on the paper runs committed so far.
  paper_chance:
    cmd: python stages/paper_chance.py
    deps:
      - stages/paper_chance.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/chance_runs.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/paper_params.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/chance.py
      - src/maddpgx/rl/checkpoint.py
      - src/maddpgx/rl/greedy.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rl/train.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/paper/params/simple_tag-openai.yaml
      - data/paper/chance_runs.yaml
      - data/paper/summary/simple_tag-openai
    params:
      - params.paper.yaml:
          - plan.greedy_episodes
    outs:
      - data/paper/chance/simple_tag.csv:
          cache: false

  paper:
    cmd: python stages/paper.py
    deps:
      - stages/paper.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/games.py
      - src/maddpgx/analysis/measures.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/paper.py
      - src/maddpgx/analysis/paper_values.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/compact.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/games_params.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/games.py
      - src/maddpgx/pages/paper.py
      - src/maddpgx/pages/plots.py
      - src/maddpgx/paper_params.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/chance.py
      - src/maddpgx/rl/greedy.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/paper_plan.md
      - data/paper/eval
      - data/paper/summary
      - data/paper/chance/simple_tag.csv
      - data/games/summary
    params:
      - params.games.yaml:
          - trained
      - params.paper.yaml:
          - paper_runs
          - paper_extensions
          - screens
          - screen_games
          - plan
    outs:
      - reports/PAPER.md:
          cache: false
      - reports/paper_values.csv:
          cache: false
      - reports/paper_figures.csv:
          cache: false
      - reports/paper_readings.csv:
          cache: false
      - reports/paper_screens.csv:
          cache: false
      - reports/paper_gaps.csv:
          cache: false
      - reports/paper_chance.csv:
          cache: false
      - reports/paper_entropy.csv:
          cache: false
      - reports/paper_public.csv:
          cache: false
      - reports/paper:
          cache: false

  report:
    cmd: python stages/report.py
    deps:
      - stages/report.py
      - src/maddpgx/__init__.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/readme.py
      - src/maddpgx/summary.py
      - reports/tables
      - reports/claims.md
      - reports/outcomes.md
      - reports/crossplay.md
      - reports/figures
    params:
      - report
      - train
      - env
      - configs
    outs:
      - reports/README.md:
          cache: false

  reproduction:
    cmd: python stages/reproduction.py
    deps:
      - stages/reproduction.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/errors.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/reproduction.py
      - src/maddpgx/summary.py
      - data/paper/tables.csv
      - data/summary/episodes
      - data/grid/findings.md
      - reports/counts.csv
      - reports/claims.json
      - reports/claims.md
      - reports/tables
    params:
      - report
      - train
      - configs
    outs:
      - reports/REPRODUCTION.md:
          cache: false

  # Both grids beside the paper (issue #20): the claims per source, runs needed, modes, collapse, touches.
  grids:
    cmd: python stages/grids.py
    deps:
      - stages/grids.py
      - src/maddpgx/__init__.py
      - src/maddpgx/analysis/__init__.py
      - src/maddpgx/analysis/claims.py
      - src/maddpgx/analysis/crossplay.py
      - src/maddpgx/analysis/metrics.py
      - src/maddpgx/analysis/power.py
      - src/maddpgx/analysis/tables.py
      - src/maddpgx/atomic.py
      - src/maddpgx/cli.py
      - src/maddpgx/config.py
      - src/maddpgx/envs/__init__.py
      - src/maddpgx/envs/adversary.py
      - src/maddpgx/envs/base.py
      - src/maddpgx/envs/crypto.py
      - src/maddpgx/envs/mpe2_tag.py
      - src/maddpgx/envs/physics.py
      - src/maddpgx/envs/push.py
      - src/maddpgx/envs/reference.py
      - src/maddpgx/envs/speaker_listener.py
      - src/maddpgx/envs/spread.py
      - src/maddpgx/envs/tag.py
      - src/maddpgx/envs/world_comm.py
      - src/maddpgx/errors.py
      - src/maddpgx/extra_runs.py
      - src/maddpgx/grids.py
      - src/maddpgx/logs.py
      - src/maddpgx/pages/__init__.py
      - src/maddpgx/pages/common.py
      - src/maddpgx/pages/crossplay.py
      - src/maddpgx/pages/extra_runs.py
      - src/maddpgx/pages/grids.py
      - src/maddpgx/pages/reproduction.py
      - src/maddpgx/rl/__init__.py
      - src/maddpgx/rl/approximator.py
      - src/maddpgx/rl/history.py
      - src/maddpgx/rl/learner.py
      - src/maddpgx/rl/networks.py
      - src/maddpgx/rl/replay.py
      - src/maddpgx/rl/rollout.py
      - src/maddpgx/rng.py
      - src/maddpgx/summary.py
      - data/paper/tables.csv
      - reports/counts.csv
      - reports/maddpg/counts.csv
      - data/summary/episodes
      - data/maddpg/summary/episodes
      - reports/grids_crossplay.csv
      - reports/extra_readings.csv
      - data/grids/findings.md
    params:
      - report
      - train
      - env
      - configs
      - params.maddpg.yaml:
          - train
          - configs
    outs:
      - reports/GRIDS.md:
          cache: false
      - reports/grids_claims.csv:
          cache: false

plots:
  - reports/figures
