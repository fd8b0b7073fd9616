# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 3 of 104 candidates
# (7 words by range, goal, tip_error alone, contrast; verdict ok).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-03.yaml --local
label: 'proposal #3'
goal: The double pendulum stands upright and still on the cart
template:
  format: The tip error is {tip_error_words}
  quantities:
    tip_error_words_value: abs(-info["distance_penalty"] - (0.0))
  labels:
    tip_error_words:
      of: tip_error_words_value
      edges:
      - 0.02671459326290191
      - 0.10685837305160764
      - 0.24043133936611719
      - 0.42743349220643057
      - 0.6678648315725478
      - 0.9617253574644687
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
  baseline: The tip error is very far from its target
  alpha: 0.5
  shift: 0.9407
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
