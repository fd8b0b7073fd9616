# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 28 of 126 candidates
# (3 words by range, goal, weighted parts (energy 0.9408, effort 0.0592), contrast; verdict ok).
# Train it: linguafluid train --config runs/burgers-p2/refine/round-0/configs/rank-28.yaml --local
label: 'proposal #28'
reward_parts:
- weight: 0.9408
  goal: 'The flow is calm: the field is near zero'
  template:
    format: The energy is {energy_words}
    quantities:
      energy_words_value: abs(info["energy"] - (0.0))
    labels:
      energy_words:
        of: energy_words_value
        edges:
        - 0.03360953237766946
        - 0.13443812951067785
        names:
        - at its target
        - near its target
        - far from its target
  reward_transform:
    kind: contrast
    baseline: The energy is far from its target
    alpha: 0.5
    shift: 0.0
- weight: 0.0592
  goal: 'The flow is calm: the field is near zero'
  template:
    format: The effort is {effort_words}
    quantities:
      effort_words_value: abs(mean(action ** 2) - (0.0))
    labels:
      effort_words:
        of: effort_words_value
        edges:
        - 0.05670774191260282
        - 0.22683096765041127
        names:
        - at its target
        - near its target
        - far from its target
  reward_transform:
    kind: contrast
    baseline: The effort is far from its target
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
