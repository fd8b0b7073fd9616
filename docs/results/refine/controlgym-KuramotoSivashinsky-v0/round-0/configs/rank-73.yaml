# Proposed by `linguafluid prompts propose` for controlgym/KuramotoSivashinsky-v0: rank 73 of 120 candidates
# (info numbers: 5 words by quantiles, own goal, contrast; verdict weak).
# Train it: linguafluid train --config runs/ks/refine/round-0/configs/rank-73.yaml --local
label: 'proposal #73'
goal: The effort is very high
template:
  format: The effort is {effort_words}
  quantities:
    effort_words_value: info["effort"]
  labels:
    effort_words:
      of: effort_words_value
      edges:
      - 0.2414717989410393
      - 0.3013578675756445
      - 0.3555365085045133
      - 0.4233940696094676
      names:
      - very low
      - low
      - moderate
      - high
      - very high
reward_transform:
  kind: contrast
  baseline: The effort is very low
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
