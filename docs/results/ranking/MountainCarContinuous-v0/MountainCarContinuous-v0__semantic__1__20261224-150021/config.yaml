task: MountainCarContinuous-v0
goal: The energy is at its target
template:
  format: The energy is {energy_words}
  quantities:
    energy_words_value: abs(500*obs[1]**2 + 0.8333*sin(3*obs[0]) - (0.813))
  labels:
    energy_words:
      of: energy_words_value
      edges:
      - 0.7041434500760995
      - 1.1730828935223458
      - 1.4433091219204064
      - 1.5914474223740296
      names:
      - at its target
      - very near its target
      - near its target
      - far from its target
      - very far from its target
env:
  id: MountainCarContinuous-v0
  imports: []
  n_envs: 1
  kwargs: {}
  rescale_actions: false
  workers: []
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
embedder:
  url: http://127.0.0.1:8100
  model: all-mpnet-base-v2
  timeout_s: 30.0
  retry_for_s: 60.0
eval_episodes: 100
reward_transform:
  kind: raw
  best: null
  worst: null
  baseline: null
  alpha: 0.5
  shift: -1.0019
label: 'proposal #13'
