# The MADDPG paper's own table on its own setup (issue #62; data/paper_plan.md, fixed before the first run):
# stage paper_params writes data/paper/params/<game>-<setup>.yaml, the grid's params file (params.maddpg.yaml:
# openai/maddpg's learner, lr 0.01, batch 1,024, an update every 100 steps after 25,600, 64 units, tau 0.01,
# clip 0.5, logits_l2 0.001) with the setup below, each game's configurations and, for a screen, its one
# departure. Train one with
#   python stages/train.py --params data/paper/params/simple_tag-openai.yaml --config adversary_maddpg
grid: maddpg
# The setup read from openai/maddpg and openai/multiagent-particle-envs (docs/paper-setup.md): the soft
# Gumbel sample as the force and the message, the original MPE's rewards, 60,000 episodes, and each agent's
# targets moved right after its own update.
setup:
  train: {episodes: 60000, explore: gumbel_soft, target_update: per_agent}
  env: {action_input: force, reward: openai}
game_env:
  simple_tag: {shaped_reward: false}  # openai's simple_tag: shape = False on both sides
configs:
  maddpg: {adversary: {algo: maddpg}, good: {algo: maddpg}}
  ddpg: {adversary: {algo: ddpg}, good: {algo: ddpg}}
  good_maddpg: {adversary: {algo: ddpg}, good: {algo: maddpg}}
  adversary_maddpg: {adversary: {algo: maddpg}, good: {algo: ddpg}}
team_configs:
  maddpg: {good: {algo: maddpg}}
  ddpg: {good: {algo: ddpg}}
# The grid: each game's configurations (16 runs of train.seeds).
games:
  simple_speaker_listener: [maddpg, ddpg]  # cooperative communication
  simple_spread: [maddpg, ddpg]  # cooperative navigation, N = 3
  simple_tag: [maddpg, ddpg, good_maddpg, adversary_maddpg]  # predator-prey
  simple_adversary: [maddpg, ddpg, good_maddpg, adversary_maddpg]  # physical deception
  simple_crypto: [maddpg, ddpg, good_maddpg, adversary_maddpg]  # covert communication
# The screens (data/paper_plan.md): each one departure from the setup toward #51's recipe, on predator-prey's
# two cross pairings (the paper's 16.1 and 10.3 touches). The training window against evaluation and
# stochastic against greedy play need no run: they read the grid's own.
screens:
  discrete: {train: {explore: gumbel}, env: {action_input: mpe2}}  # mpe2's one-hot action indices
  shaped: {env: {shaped_reward: true}}  # mpe2's shaped simple_tag reward
  episodes_25k: {train: {episodes: 25000}}
  after_all: {train: {target_update: after_all}}  # Algorithm 1's target updates
screen_games:
  simple_tag: [adversary_maddpg, good_maddpg]
  # Revision 1 (data/paper_plan.md): cooperative communication's figures lie outside our intervals; its
  # screens are every one but shaped (simple_tag's key alone).
  simple_speaker_listener: [maddpg, ddpg]
  simple_spread: [maddpg, ddpg]  # revision 2: cooperative navigation's figures lie outside our intervals too
  simple_crypto: [maddpg]  # revision 4: covert communication's MADDPG figure lies outside our interval
# What git keeps of a run (maddpgx.compact; issue #62: at most 0.5 MB a run): every episode's outcomes,
# rewards and distances in float16, each team's action entropy as its mean over blocks of this many episodes.
entropy_block: 100
# The train stages (dvc.yaml: train_paper@<game>-<setup>-<config>), one line added as each run is committed
# with its outputs, so that a fresh clone trains nothing.
paper_runs:
  simple_tag-openai-good_maddpg: {game: simple_tag, setup: openai, config: good_maddpg}
  simple_tag-openai-adversary_maddpg: {game: simple_tag, setup: openai, config: adversary_maddpg}
  simple_speaker_listener-openai-ddpg: {game: simple_speaker_listener, setup: openai, config: ddpg}
  simple_speaker_listener-openai-maddpg: {game: simple_speaker_listener, setup: openai, config: maddpg}
  simple_spread-openai-maddpg: {game: simple_spread, setup: openai, config: maddpg}
  simple_spread-openai-ddpg: {game: simple_spread, setup: openai, config: ddpg}
  simple_adversary-openai-maddpg: {game: simple_adversary, setup: openai, config: maddpg}
  simple_adversary-openai-ddpg: {game: simple_adversary, setup: openai, config: ddpg}
  simple_speaker_listener-discrete-maddpg: {game: simple_speaker_listener, setup: discrete, config: maddpg}
  simple_speaker_listener-discrete-ddpg: {game: simple_speaker_listener, setup: discrete, config: ddpg}
  simple_speaker_listener-after_all-maddpg: {game: simple_speaker_listener, setup: after_all, config: maddpg}
  simple_speaker_listener-after_all-ddpg: {game: simple_speaker_listener, setup: after_all, config: ddpg}
  simple_speaker_listener-episodes_25k-maddpg: {game: simple_speaker_listener, setup: episodes_25k, config: maddpg}
  simple_speaker_listener-episodes_25k-ddpg: {game: simple_speaker_listener, setup: episodes_25k, config: ddpg}
  simple_tag-episodes_25k-good_maddpg: {game: simple_tag, setup: episodes_25k, config: good_maddpg}
  simple_tag-episodes_25k-adversary_maddpg: {game: simple_tag, setup: episodes_25k, config: adversary_maddpg}
  simple_spread-episodes_25k-ddpg: {game: simple_spread, setup: episodes_25k, config: ddpg}
  simple_crypto-openai-ddpg: {game: simple_crypto, setup: openai, config: ddpg}
  simple_crypto-openai-maddpg: {game: simple_crypto, setup: openai, config: maddpg}
  simple_crypto-openai-adversary_maddpg: {game: simple_crypto, setup: openai, config: adversary_maddpg}
  simple_crypto-openai-good_maddpg: {game: simple_crypto, setup: openai, config: good_maddpg}
  simple_spread-episodes_25k-maddpg: {game: simple_spread, setup: episodes_25k, config: maddpg}
  simple_crypto-episodes_25k-maddpg: {game: simple_crypto, setup: episodes_25k, config: maddpg}
  simple_crypto-discrete-maddpg: {game: simple_crypto, setup: discrete, config: maddpg}
  simple_tag-openai-ddpg: {game: simple_tag, setup: openai, config: ddpg}
  simple_adversary-openai-adversary_maddpg: {game: simple_adversary, setup: openai, config: adversary_maddpg}
  simple_tag-openai-maddpg: {game: simple_tag, setup: openai, config: maddpg}
# More seeds of a committed run (the plan's internal pilot extends a comparison to plan.max_runs pairs; dvc.yaml:
# train_paper_extension@<game>-<setup>-<config>-seeds<first>-<last>), one line as each is committed.
paper_extensions:
  simple_speaker_listener-openai-maddpg-seeds8-15: {game: simple_speaker_listener, setup: openai, config: maddpg, first: 8, last: 15}
  simple_speaker_listener-openai-ddpg-seeds8-15: {game: simple_speaker_listener, setup: openai, config: ddpg, first: 8, last: 15}
# data/paper_plan.md's reading (stages paper_eval and paper): N and its cap, the evaluation episodes a seed
# (stochastic: the primary window; greedy), the training window, δ per measure, the paper's figures (in our
# measures' units: shares 0-1) and the paired comparisons; `direction`: one the paper's figures order (a game's
# direction verdict reads these), `primary: false`: a secondary reading.
plan:
  runs: 8
  max_runs: 16
  stochastic_episodes: 4000
  greedy_episodes: 1000
  window: 1000
  alpha: 0.05
  delta: {target_reached: 0.05, distance: 0.05, collisions: 0.05, touches: 0.25, good_success: 0.05,
          adversary_success: 0.05, bob_over_eve: 0.05}
  figures:
    - {game: simple_speaker_listener, measure: target_reached, config: maddpg, value: 0.84}
    - {game: simple_speaker_listener, measure: target_reached, config: ddpg, value: 0.32}
    - {game: simple_speaker_listener, measure: distance, config: maddpg, value: 0.133}
    - {game: simple_speaker_listener, measure: distance, config: ddpg, value: 0.456}
    - {game: simple_spread, measure: distance, config: maddpg, value: 1.767}
    - {game: simple_spread, measure: distance, config: ddpg, value: 1.858}
    - {game: simple_spread, measure: collisions, config: maddpg, value: 0.209}
    - {game: simple_spread, measure: collisions, config: ddpg, value: 0.375}
    - {game: simple_tag, measure: touches, config: adversary_maddpg, value: 16.1}
    - {game: simple_tag, measure: touches, config: good_maddpg, value: 10.3}
    - {game: simple_adversary, measure: good_success, config: good_maddpg, value: 0.94}
    - {game: simple_adversary, measure: adversary_success, config: good_maddpg, value: 0.164}
    - {game: simple_crypto, measure: bob_over_eve, config: maddpg, value: 0.524}
    - {game: simple_crypto, measure: bob_over_eve, config: ddpg, value: 0.251}
  screen_measures:  # what each screened game's screens are read on
    simple_tag: [touches]
    simple_speaker_listener: [target_reached, distance]  # revision 1
    simple_spread: [distance, collisions]  # revision 2
    simple_crypto: [bob_over_eve]  # revision 4
  comparisons:
    - {game: simple_speaker_listener, treated: maddpg, baseline: ddpg, side: good, measure: target_reached, direction: true}
    - {game: simple_speaker_listener, treated: maddpg, baseline: ddpg, side: good, measure: distance, primary: false}
    - {game: simple_spread, treated: maddpg, baseline: ddpg, side: good, measure: distance, direction: true}
    - {game: simple_spread, treated: maddpg, baseline: ddpg, side: good, measure: collisions, primary: false}
    - {game: simple_tag, treated: adversary_maddpg, baseline: ddpg, side: adversary, measure: touches, direction: true}
    - {game: simple_tag, treated: maddpg, baseline: good_maddpg, side: adversary, measure: touches, direction: true}
    - {game: simple_tag, treated: good_maddpg, baseline: ddpg, side: good, measure: touches}
    - {game: simple_tag, treated: maddpg, baseline: adversary_maddpg, side: good, measure: touches}
    - {game: simple_adversary, treated: good_maddpg, baseline: ddpg, side: good, measure: good_success, direction: true}
    - {game: simple_adversary, treated: good_maddpg, baseline: ddpg, side: good, measure: adversary_success, primary: false}
    - {game: simple_adversary, treated: adversary_maddpg, baseline: ddpg, side: adversary, measure: adversary_success}
    - {game: simple_adversary, treated: maddpg, baseline: good_maddpg, side: adversary, measure: adversary_success}
    - {game: simple_adversary, treated: maddpg, baseline: adversary_maddpg, side: good, measure: good_success}
    - {game: simple_crypto, treated: maddpg, baseline: ddpg, side: good, measure: bob_over_eve, direction: true}
    - {game: simple_crypto, treated: good_maddpg, baseline: ddpg, side: good, measure: bob_over_eve}
    - {game: simple_crypto, treated: adversary_maddpg, baseline: ddpg, side: adversary, measure: adversary_success}
