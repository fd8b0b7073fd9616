# Proposed by `linguafluid prompts propose` for MountainCarContinuous-v0: rank 3 of 39 candidates
# (7 words by quantiles, own goal, raw; verdict ok).
# Train it: linguafluid train --config runs/mcc-s2/refine/round-0/configs/rank-03.yaml --local
label: 'proposal #3'
goal: The energy is at its target
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(500*obs[1]**2 + 0.8333*sin(3*obs[0]) - (0.813))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.5768942856018426
      - 1.05312387628631
      - 1.2906954171101412
      - 1.446306000669942
      - 1.551813324091932
      - 1.6161649681548553
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
reward_transform:
  kind: raw
  alpha: 0.5
  shift: -1.0019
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
