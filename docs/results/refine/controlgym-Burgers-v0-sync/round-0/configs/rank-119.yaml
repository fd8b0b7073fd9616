# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 119 of 126 candidates
# (info numbers: 7 words by range, goal, projection; verdict weak).
# Train it: linguafluid train --config runs/burgers-p2/refine/round-0/configs/rank-119.yaml --local
label: 'proposal #119'
goal: 'The flow is calm: the field is near zero'
template:
  format: The effort is {effort_words}
  quantities:
    effort_words_value: info["effort"]
  labels:
    effort_words:
      of: effort_words_value
      edges:
      - 0.21771370353769165
      - 0.26648969915031395
      - 0.31526569476293625
      - 0.36404169037555856
      - 0.41281768598818086
      - 0.46159368160080316
      names:
      - extremely low
      - very low
      - low
      - moderate
      - high
      - very high
      - extremely high
reward_transform:
  kind: projection
  baseline: The effort is extremely high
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
