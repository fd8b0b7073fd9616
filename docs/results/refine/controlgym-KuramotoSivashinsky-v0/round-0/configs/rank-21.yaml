# Proposed by `linguafluid prompts propose` for controlgym/KuramotoSivashinsky-v0: rank 21 of 120 candidates
# (5 words by quantiles, goal, projection; verdict ok).
# Train it: linguafluid train --config runs/ks/refine/round-0/configs/rank-21.yaml --local
label: 'proposal #21'
goal: 'The flow is calm: the field is near zero'
template:
  format: The energy is {energy_words} and the effort is {effort_words}
  quantities:
    energy_words_value: abs(info["energy"] - (0.0))
    effort_words_value: abs(mean(action ** 2) - (0.0))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 2.902463957798386
      - 4.80921491337413
      - 8.340367740845439
      - 15.847157720042436
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
    effort_words:
      of: effort_words_value
      edges:
      - 0.2414717989410393
      - 0.3013578675756445
      - 0.3555365085045133
      - 0.4233940696094676
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
reward_transform:
  kind: projection
  baseline: The energy is very far from its target and the effort is very far from its target
  alpha: 0.5
  shift: 0.0
embedder:
  model: all-mpnet-base-v2
env:
  id: controlgym/KuramotoSivashinsky-v0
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
