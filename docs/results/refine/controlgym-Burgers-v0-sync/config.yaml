# Refined by `linguafluid prompts propose --refine 1` for controlgym/Burgers-v0: round 0's rank 1 (3 words by quantiles, own goal, weighted parts (energy 0.9421, effort 0.05791), contrast),
# fitness -245.9 after 49152 training steps, the best of 8 trained candidates.
label: refined, weighted parts, synchronous halving
reward_parts:
- weight: 0.9421
  goal: The energy is at its target
  template:
    format: The energy is {energy_words}
    quantities:
      energy_words_value: abs(info["energy"] - (0.0))
    labels:
      energy_words:
        of: energy_words_value
        edges:
        - 0.05374970796341946
        - 0.09902125654116753
        names:
        - at its target
        - near its target
        - far from its target
  reward_transform:
    kind: contrast
    baseline: The energy is far from its target
    alpha: 0.5
    shift: 0.0
- weight: 0.05791
  goal: The effort is at its target
  template:
    format: The effort is {effort_words}
    quantities:
      effort_words_value: abs(mean(action ** 2) - (0.0))
    labels:
      effort_words:
        of: effort_words_value
        edges:
        - 0.2805933083243789
        - 0.37074353697049944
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
