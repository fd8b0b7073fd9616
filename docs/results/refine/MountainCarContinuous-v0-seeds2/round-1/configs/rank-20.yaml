# Proposed by `linguafluid prompts propose` for MountainCarContinuous-v0: rank 20 of 39 candidates
# (7 words by range, own goal, contrast; verdict ok).
# Train it: linguafluid train --config runs/mcc-s2/refine/round-1/configs/rank-20.yaml --local
label: 'proposal #20'
goal: The energy is at its target
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(500*obs[1]**2 + 0.8333*sin(3*obs[0]) - (0.813))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.03352537404924463
      - 0.13410149619697853
      - 0.30172836644320167
      - 0.5364059847879141
      - 0.8381343512311159
      - 1.2069134657728067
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
  shift: -0.1912
embedder:
  model: all-mpnet-base-v2
env:
  id: MountainCarContinuous-v0
  n_envs: 1
ppo:
  learning_rate: 7.77e-05
  n_steps: 8
  batch_size: 256
  n_epochs: 10
  gamma: 0.9999
  gae_lambda: 0.9
  clip_range: 0.1
  ent_coef: 0.00429
  vf_coef: 0.19
  max_grad_norm: 5.0
  net_arch:
  - 64
  - 64
  activation_fn: tanh
  ortho_init: false
  log_std_init: -3.29
  use_sde: true
  sde_sample_freq: -1
  normalize: true
timesteps: 20000
