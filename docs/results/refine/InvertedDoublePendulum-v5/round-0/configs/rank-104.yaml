# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 104 of 104 candidates
# (3 words by range, own goal, tip_error alone, contrast; verdict flat).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-104.yaml --local
label: 'proposal #104'
goal: The tip error is at its target
template:
  format: The tip error is {tip_error_words}
  quantities:
    tip_error_words_value: abs(-info["distance_penalty"] - (0.0))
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
reward_transform:
  kind: contrast
  baseline: The tip error is far from its target
  alpha: 0.5
  shift: 0.0246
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
