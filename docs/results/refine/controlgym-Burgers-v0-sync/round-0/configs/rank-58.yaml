# Proposed by `linguafluid prompts propose` for controlgym/Burgers-v0: rank 58 of 126 candidates
# (7 words by range, goal, weighted parts (energy 0.8956, effort 0.1044), contrast; verdict ok).
# Train it: linguafluid train --config runs/burgers-p2/refine/round-0/configs/rank-58.yaml --local
label: 'proposal #58'
reward_parts:
- weight: 0.1044
  goal: 'The flow is calm: the field is near zero'
  template:
    format: The effort is {effort_words}
    quantities:
      effort_words_value: abs(mean(action ** 2) - (0.0))
    labels:
      effort_words:
        of: effort_words_value
        edges:
        - 0.01041570769823317
        - 0.04166283079293268
        - 0.09374136928409854
        - 0.16665132317173073
        - 0.2603926924558293
        - 0.37496547713639417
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
    baseline: The effort is very far from its target
    alpha: 0.5
    shift: 0.0
- weight: 0.8956
  goal: 'The flow is calm: the field is near zero'
  template:
    format: The energy is {energy_words}
    quantities:
      energy_words_value: abs(info["energy"] - (0.0))
    labels:
      energy_words:
        of: energy_words_value
        edges:
        - 0.006173179416306635
        - 0.02469271766522654
        - 0.055558614746759716
        - 0.09877087066090616
        - 0.1543294854076659
        - 0.22223445898703886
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
