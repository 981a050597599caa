# Pilots of the `normal` configuration (issue #12): which of the paper's open choices put MADDPG
# vs MADDPG on simple_tag into the paper's regime. A pilot is params.yaml with `defaults` and then
# its own `set` applied (dotted keys), so that every pilot names every varied choice explicitly
# and stays what it was when params.yaml changes. `scripts/pilot.py NAME` trains one.
defaults:
  # Today's settings before the calibration: original MADDPG's recipe, mpe2's shaped reward.
  train.warmup_steps: 25600
  train.explore: gumbel
  train.logits_l2: 0.001
  train.grad_clip: 0.5
  env.reward: mpe2
  env.prey_boundary_penalty: true
  env.continuous_actions: false
  # Round 2's choices (issue #19), at today's values: original MADDPG's schedule and mpe2's action input.
  train.update_every: 100
  env.action_input: mpe2
  train.noise: gaussian
# The pilot whose settings params.yaml runs (tests/test_calibration.py checks it): the closest to the paper.
chosen: port
pilots:
  baseline:
    about: today's settings (original MADDPG's recipe, mpe2's shaped reward)
    set: {}
  port:
    about: "a straightforward port: learn from the first minibatch, argmax of softmax + N(0, 0.1), no logit penalty, no clipping"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null}
  paper_reward:
    about: "the paper's eq. 15-16 as written (prey -10 once when caught; each predator its own distance), mpe2's boundary penalty kept"
    set: {env.reward: paper}
  paper_reward_literal:
    about: "eq. 15-16 with nothing else: no boundary penalty for the prey"
    set: {env.reward: paper, env.prey_boundary_penalty: false}
  port_keep_warmup:
    about: "the port with today's warm-up (25,600 transitions)"
    set: {train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null}
  port_gumbel:
    about: "the port with today's Gumbel exploration"
    set: {train.warmup_steps: 1024, train.logits_l2: 0.0, train.grad_clip: null}
  port_keep_l2:
    about: "the port with today's logit penalty 1e-3"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.grad_clip: null}
  port_keep_clip:
    about: "the port with today's gradient clipping 0.5"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0}
  warmup_only:
    about: "today's recipe, learning from the first minibatch"
    set: {train.warmup_steps: 1024}
  port_keep_clip_paper_reward:
    about: "the port with today's gradient clipping, on the paper's eq. 15-16"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, env.reward: paper}
  # Round 2 (issue #19): Algorithm 1's schedule read literally, an update round at every env step.
  port_every_step:
    about: "the port on Algorithm 1's schedule: an update round at every env step (100x original MADDPG's)"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null, train.update_every: 1}
  # Round 2 (issue #19): the original MPE's action pathway, the env taking the 5-vector as the force.
  force_soft:
    about: "original MADDPG's pathway: its recipe, acting by the soft Gumbel-softmax sample sent to the env as the force vector"
    set: {env.action_input: force, train.explore: gumbel_soft}
  port_force_soft:
    about: "the port with the soft Gumbel-softmax sample sent as the force vector (in place of its softmax + noise argmax)"
    set: {train.warmup_steps: 1024, train.explore: gumbel_soft, train.logits_l2: 0.0, train.grad_clip: null, env.action_input: force}
  tanh_gauss:
    about: "section 3's tanh actors, a = tanh + N(0, 0.1) unclipped as the force vector; original MADDPG's recipe otherwise"
    set: {env.action_input: force, env.continuous_actions: true, train.noise: gaussian}
  port_tanh_gauss:
    about: "the port with section 3's tanh actors, a = tanh + N(0, 0.1) unclipped as the force vector"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null, env.action_input: force, env.continuous_actions: true, train.noise: gaussian}
  tanh_ou:
    about: "section 3's tanh actors with DDPG's Ornstein-Uhlenbeck noise (theta 0.15, sigma 0.1) as the force vector; original MADDPG's recipe otherwise"
    set: {env.action_input: force, env.continuous_actions: true, train.noise: ou, train.ou_theta: 0.15}
  port_tanh_ou:
    about: "the port with section 3's tanh actors and Ornstein-Uhlenbeck noise (theta 0.15, sigma 0.1) as the force vector"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null, env.action_input: force, env.continuous_actions: true, train.noise: ou, train.ou_theta: 0.15}
  # Round 2 (issue #19): each pathway option with the port on Algorithm 1's schedule.
  port_force_soft_every_step:
    about: "port_force_soft on Algorithm 1's schedule (an update round at every env step)"
    set: {train.warmup_steps: 1024, train.explore: gumbel_soft, train.logits_l2: 0.0, train.grad_clip: null, env.action_input: force, train.update_every: 1}
  port_tanh_gauss_every_step:
    about: "port_tanh_gauss on Algorithm 1's schedule (an update round at every env step)"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null, env.action_input: force, env.continuous_actions: true, train.noise: gaussian, train.update_every: 1}
  port_tanh_ou_every_step:
    about: "port_tanh_ou on Algorithm 1's schedule (an update round at every env step)"
    set: {train.warmup_steps: 1024, train.explore: softmax_noise, train.logits_l2: 0.0, train.grad_clip: null, env.action_input: force, env.continuous_actions: true, train.noise: ou, train.ou_theta: 0.15, train.update_every: 1}
