# Proposed by `linguafluid prompts propose` for MountainCarContinuous-v0: rank 19 of 39 candidates
# (7 words by range, own goal, raw; verdict ok).
# Train it: linguafluid train --config runs/mcc-s2/refine/round-0/configs/rank-19.yaml --local
label: 'proposal #19'
goal: The energy is at its target
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(500*obs[1]**2 + 0.8333*sin(3*obs[0]) - (0.813))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.03343761046515327
      - 0.13375044186061308
      - 0.3009384941863794
      - 0.5350017674424523
      - 0.8359402616288318
      - 1.2037539767455177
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
  shift: -0.959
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
