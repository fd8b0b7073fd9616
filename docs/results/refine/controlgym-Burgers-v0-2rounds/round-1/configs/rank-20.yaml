# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 20 of 39 candidates
# (7 words by range, own goal, raw; verdict ok).
# Train it: linguafluid train --config /tmp/lfbench/work/controlgym-Burgers-v0-2rounds/round-1/configs/rank-20.yaml --local
label: 'proposal #20'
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
      - 0.0038180037378487534
      - 0.015272014951395014
      - 0.03436203364063878
      - 0.061088059805580054
      - 0.09545009344621885
      - 0.1374481345625551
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
      - 0.009802559853869883
      - 0.039210239415479534
      - 0.08822303868482895
      - 0.15684095766191813
      - 0.2450639963467471
      - 0.3528921547393158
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
