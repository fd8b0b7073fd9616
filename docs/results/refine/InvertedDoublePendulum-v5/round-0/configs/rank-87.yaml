# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 87 of 104 candidates
# (3 words by range, goal, raw; verdict weak).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-87.yaml --local
label: 'proposal #87'
goal: The double pendulum stands upright and still on the cart
template:
  format: The tip error is {tip_error_words} and the swing is {swing_words}
  quantities:
    tip_error_words_value: abs(-info["distance_penalty"] - (0.0))
    swing_words_value: abs(-info["velocity_penalty"] - (0.0))
  labels:
    tip_error_words:
      of: tip_error_words_value
      edges:
      - 0.14544611887579928
      - 0.5817844755031971
      names:
      - at its target
      - near its target
      - far from its target
    swing_words:
      of: swing_words_value
      edges:
      - 0.028376244619164884
      - 0.11350497847665954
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
