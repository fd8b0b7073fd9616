# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 67 of 104 candidates
# (5 words by quantiles, goal, swing alone, contrast; verdict ok).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-67.yaml --local
label: 'proposal #67'
goal: The double pendulum stands upright and still on the cart
template:
  format: The swing is {swing_words}
  quantities:
    swing_words_value: abs(-info["velocity_penalty"] - (0.0))
  labels:
    swing_words:
      of: swing_words_value
      edges:
      - 0.05145037074610892
      - 0.09566983112142864
      - 0.13413496749235493
      - 0.1761552623965216
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
reward_transform:
  kind: contrast
  baseline: The swing is very far from its target
  alpha: 0.5
  shift: 0.7109
embedder:
  model: all-mpnet-base-v2
env:
  id: InvertedDoublePendulum-v5
  n_envs: 1
ppo:
  learning_rate: 0.000155454
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.8
  clip_range: 0.4
  ent_coef: 1.05057e-06
  vf_coef: 0.695929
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
