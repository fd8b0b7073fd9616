# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 16 of 126 candidates
# (7 words by quantiles, own goal, energy alone, contrast; verdict ok).
# Train it: linguafluid train --config runs/burgers-p2/refine/round-0/configs/rank-16.yaml --local
label: 'proposal #16'
goal: The energy is at its target
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(info["energy"] - (0.0))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.03454159364370514
      - 0.04908987061568142
      - 0.06600982639355864
      - 0.08447628519530488
      - 0.10980868052465352
      - 0.16864230860497587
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
  baseline: The energy is very far from its target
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
