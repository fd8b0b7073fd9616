# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 75 of 104 candidates
# (7 words by range, own goal, swing alone, contrast; verdict weak).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-75.yaml --local
label: 'proposal #75'
goal: The swing is at its target
template:
  format: The swing is {swing_words}
  quantities:
    swing_words_value: abs(-info["velocity_penalty"] - (0.0))
  labels:
    swing_words:
      of: swing_words_value
      edges:
      - 0.005211963297397632
      - 0.020847853189590527
      - 0.04690766967657869
      - 0.08339141275836211
      - 0.13029908243494082
      - 0.18763067870631475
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
  baseline: The swing is very far from its target
  alpha: 0.5
  shift: 0.1678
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
