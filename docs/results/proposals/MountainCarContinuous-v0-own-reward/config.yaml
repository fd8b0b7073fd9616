# Proposed by `linguafluid prompts propose` for MountainCarContinuous-v0: rank 1 of 39 candidates
# (7 words by quantiles, own goal, raw; verdict weak).
# Train it: linguafluid train --config /tmp/props/mcc-own/config.yaml --local
goal: The position is at its target
template:
  format: The position is {position_words}
  quantities:
    position_words_value: abs(obs[0] - (0.45))
  labels:
    position_words:
      of: position_words_value
      edges:
      - 0.6640478129897798
      - 0.8358459719589778
      - 0.9356691445623125
      - 1.0038630144936698
      - 1.0928641506603785
      - 1.2535514610154288
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
reward_transform:
  kind: raw
  alpha: 0.5
  shift: -1.0018
env:
  id: MountainCarContinuous-v0
  n_envs: 1
ppo:
  learning_rate: 7.77e-05
  n_steps: 8
  batch_size: 256
  n_epochs: 10
  gamma: 0.9999
  gae_lambda: 0.9
  clip_range: 0.1
  ent_coef: 0.00429
  vf_coef: 0.19
  max_grad_norm: 5.0
  net_arch:
  - 64
  - 64
  log_std_init: -3.29
  use_sde: true
  sde_sample_freq: -1
timesteps: 20000
