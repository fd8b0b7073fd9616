task: cylinder
goal: The body feels no drag
template:
  format: The body feels {amount} drag
  quantities:
    drag: abs(info["C_P"])
  labels:
    amount:
      of: drag
      edges:
      - 0.05
      - 0.15
      - 0.25
      - 0.4
      - 0.6
      - 0.8
      - 1.0
      names:
      - 'no'
      - almost no
      - very little
      - little
      - some
      - a lot of
      - much
      - heavy
env:
  id: LinguaFluid/CylinderWake-v2
  n_envs: 1
  kwargs:
    xi0:
    - 0
    - 12
  rescale_actions: true
ppo:
  learning_rate: 0.0003
  n_steps: 480
  batch_size: 60
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch:
  - 64
  - 64
  log_std_init: -1.5
  use_sde: false
  sde_sample_freq: -1
timesteps: 60000
embedder:
  url: http://127.0.0.1:8100
  model: null
  timeout_s: 30.0
  retry_for_s: 60.0
eval_episodes: 100
reward_transform:
  kind: contrast
  best: null
  worst: null
  baseline: The body feels heavy drag
  alpha: 0.5
