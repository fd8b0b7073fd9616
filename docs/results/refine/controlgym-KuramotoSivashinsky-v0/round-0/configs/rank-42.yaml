# Proposed by `linguafluid prompts propose` for controlgym/KuramotoSivashinsky-v0: rank 42 of 120 candidates
# (7 words by range, goal, projection; verdict weak).
# Train it: linguafluid train --config runs/ks/refine/round-0/configs/rank-42.yaml --local
label: 'proposal #42'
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
      - 0.960679826801733
      - 3.842719307206932
      - 8.646118441215597
      - 15.370877228827728
      - 24.01699567004333
      - 34.58447376486239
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
      - 0.01044620998522994
      - 0.04178483994091976
      - 0.09401588986706946
      - 0.16713935976367905
      - 0.26115524963074854
      - 0.37606355946827785
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
reward_transform:
  kind: projection
  baseline: The energy is very far from its target and the effort is very far from its target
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
