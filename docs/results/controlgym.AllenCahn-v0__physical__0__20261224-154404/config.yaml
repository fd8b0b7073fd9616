task: controlgym.AllenCahn-v0
goal: null
template: null
env:
  id: controlgym/AllenCahn-v0
  imports: []
  n_envs: 1
  kwargs: {}
  rescale_actions: false
  workers: []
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
