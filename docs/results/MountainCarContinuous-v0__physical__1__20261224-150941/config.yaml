task: MountainCarContinuous-v0
goal: null
template: null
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
  model: null
  timeout_s: 30.0
  retry_for_s: 60.0
eval_episodes: 100
reward_transform:
  kind: raw
  best: null
  worst: null
  baseline: null
  alpha: 0.5
  shift: 0.0
label: null
