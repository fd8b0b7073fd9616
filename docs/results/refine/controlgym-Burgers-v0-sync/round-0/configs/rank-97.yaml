# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 97 of 126 candidates
# (7 words by quantiles, goal, effort alone, contrast; verdict weak).
# Train it: linguafluid train --config runs/burgers-p2/refine/round-0/configs/rank-97.yaml --local
label: 'proposal #97'
goal: 'The flow is calm: the field is near zero'
template:
  format: The effort is {effort_words}
  quantities:
    effort_words_value: abs(mean(action ** 2) - (0.0))
  labels:
    effort_words:
      of: effort_words_value
      edges:
      - 0.21887255687248278
      - 0.26551721548734203
      - 0.3041268377433258
      - 0.3468417997572279
      - 0.39312391270864677
      - 0.44349384253485236
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
reward_transform:
  kind: contrast
  baseline: The effort is very far from its target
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
