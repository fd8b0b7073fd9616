# Proposed by `linguafluid prompts propose` for Acrobot-v1: rank 10 of 39 candidates
# (numbers, goal, contrast; verdict ok).
# Train it: linguafluid train --config /tmp/lfbench/work/Acrobot-v1/round-0/configs/rank-10.yaml --local
label: 'proposal #10'
goal: The tip of the arm swings high above the bar
template:
  format: The tip height is {tip_height_number:.2f}
  quantities:
    tip_height_number: -obs[0] - (obs[0]*obs[2] - obs[1]*obs[3])
  labels: {}
reward_transform:
  kind: contrast
  baseline: The tip height is -2.00
  alpha: 0.5
  shift: 0.0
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
