# Proposed by `linguafluid prompts propose` for Acrobot-v1: rank 18 of 39 candidates
# (7 words by range, goal, projection; verdict ok).
# Train it: linguafluid train --config /tmp/lfbench/work/Acrobot-v1/round-1/configs/rank-18.yaml --local
label: 'proposal #18'
goal: The tip of the arm swings high above the bar
template:
  format: The tip height is {tip_height_words}
  quantities:
    tip_height_words_value: abs(-obs[0] - (obs[0]*obs[2] - obs[1]*obs[3]) - (2.0))
  labels:
    tip_height_words:
      of: tip_height_words_value
      edges:
      - 0.08135525885692789
      - 0.32542103542771156
      - 0.732197329712351
      - 1.3016841417108462
      - 2.0338814714231974
      - 2.928789318849404
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
reward_transform:
  kind: projection
  baseline: The tip height is very far from its target
  alpha: 0.5
  shift: -0.4683
embedder:
  model: all-mpnet-base-v2
env:
  id: Acrobot-v1
  n_envs: 16
ppo:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 64
  n_epochs: 4
  gamma: 0.99
  gae_lambda: 0.94
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch:
  - 64
  - 64
  activation_fn: tanh
  ortho_init: true
  log_std_init: 0.0
  use_sde: false
  sde_sample_freq: -1
  normalize: true
timesteps: 1000000
