# Proposed by `linguafluid prompts propose` for MountainCarContinuous-v0: rank 35 of 39 candidates
# (3 words by range, goal, raw; verdict ok).
# Train it: linguafluid train --config runs/mcc-s2/refine/round-0/configs/rank-35.yaml --local
label: 'proposal #35'
goal: The car has the energy to reach the flag on top of the right hill
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(500*obs[1]**2 + 0.8333*sin(3*obs[0]) - (0.813))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.18204921253250114
      - 0.7281968501300046
      names:
      - at its target
      - near its target
      - far from its target
reward_transform:
  kind: raw
  alpha: 0.5
  shift: -0.3921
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
