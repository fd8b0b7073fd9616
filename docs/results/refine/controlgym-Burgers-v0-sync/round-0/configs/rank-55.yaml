# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 55 of 126 candidates
# (3 words by quantiles, own goal, raw; verdict ok).
# Train it: linguafluid train --config runs/burgers-p2/refine/round-0/configs/rank-55.yaml --local
label: 'proposal #55'
goal: The energy is at its target and the effort is at its target
template:
  format: The energy is {energy_words} and the effort is {effort_words}
  quantities:
    energy_words_value: abs(info["energy"] - (0.0))
    effort_words_value: abs(mean(action ** 2) - (0.0))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.05374970796341946
      - 0.09902125654116753
      names:
      - at its target
      - near its target
      - far from its target
    effort_words:
      of: effort_words_value
      edges:
      - 0.2805933083243789
      - 0.37074353697049944
      names:
      - at its target
      - near its target
      - far from its target
reward_transform:
  kind: raw
  alpha: 0.5
  shift: 0.0
embedder:
  model: all-mpnet-base-v2
env:
  id: controlgym/Burgers-v0
  n_envs: 1
ppo:
  learning_rate: 0.0003
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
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
  normalize: false
timesteps: 1000000
