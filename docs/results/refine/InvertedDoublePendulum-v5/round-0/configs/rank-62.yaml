# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 62 of 104 candidates
# (5 words by range, goal, contrast; verdict ok).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-62.yaml --local
label: 'proposal #62'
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
      - 0.05236060279528776
      - 0.20944241118115103
      - 0.4712454251575897
      - 0.8377696447246041
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
    swing_words:
      of: swing_words_value
      edges:
      - 0.010215448062899361
      - 0.040861792251597445
      - 0.09193903256609423
      - 0.16344716900638978
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
reward_transform:
  kind: contrast
  baseline: The tip error is very far from its target and the swing is very far from its target
  alpha: 0.5
  shift: 0.7709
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
