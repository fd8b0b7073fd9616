# Refined by `linguafluid prompts propose --refine 2` for MountainCarContinuous-v0: round 1's rank 2 (7 words by quantiles, goal, projection),
# fitness 93.18 after 32768 training steps, the best of 16 trained candidates.
label: refined, 2 seeds a trial
goal: The car has the energy to reach the flag on top of the right hill
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(500*obs[1]**2 + 0.8333*sin(3*obs[0]) - (0.813))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.687086690353628
      - 1.0489844483027833
      - 1.2548865538123894
      - 1.4400264121690296
      - 1.5447269970147202
      - 1.6268535335773304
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
  baseline: The energy is very far from its target
  alpha: 0.5
  shift: -0.494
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
