# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 19 of 39 candidates
# (7 words by quantiles, own goal, raw; verdict ok).
# Train it: linguafluid train --config /tmp/lfbench/work/controlgym-Burgers-v0-2rounds/round-1/configs/rank-19.yaml --local
label: 'proposal #19'
goal: The energy is at its target and the effort is at its target
template:
  format: The energy is {energy_words} and the effort is {effort_words}
  quantities:
    energy_words_value: abs(info["energy"] - (0.0))
    effort_words_value: abs(mean(action ** 2) - (0.0))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.005382222727350953
      - 0.008811368139261328
      - 0.019915261093840578
      - 0.04205796034265745
      - 0.07041835181950497
      - 0.11320721497458049
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
    effort_words:
      of: effort_words_value
      edges:
      - 0.012321548394540142
      - 0.0182470328987933
      - 0.027934380222770373
      - 0.22689300798651021
      - 0.3105803809488845
      - 0.39449069374848095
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
  shift: 0.0
embedder:
  model: all-mpnet-base-v2
env:
  id: controlgym/Burgers-v0
  n_envs: 1
ppo:
  learning_rate: 0.0003
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch:
  - 64
  - 64
  activation_fn: tanh
  ortho_init: true
  log_std_init: 0.0
  use_sde: false
  sde_sample_freq: -1
  normalize: false
timesteps: 1000000
