# Proposed by `linguafluid prompts propose` for controlgym/KuramotoSivashinsky-v0: rank 15 of 120 candidates
# (5 words by range, goal, raw; verdict ok).
# Train it: linguafluid train --config runs/ks/refine/round-0/configs/rank-15.yaml --local
label: 'proposal #15'
goal: 'The flow is calm: the field is near zero'
template:
  format: The energy is {energy_words} and the effort is {effort_words}
  quantities:
    energy_words_value: abs(info["energy"] - (0.0))
    effort_words_value: abs(mean(action ** 2) - (0.0))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 1.8829324605313973
      - 7.531729842125589
      - 16.94639214478257
      - 30.126919368502357
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
    effort_words:
      of: effort_words_value
      edges:
      - 0.02047457157105069
      - 0.08189828628420276
      - 0.18427114413945617
      - 0.32759314513681104
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
reward_transform:
  kind: raw
  alpha: 0.5
  shift: 0.0
embedder:
  model: all-mpnet-base-v2
env:
  id: controlgym/KuramotoSivashinsky-v0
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
