task: pendulum
goal: The pendulum is upright and still
template:
  format: The pendulum is {position} and {motion}
  quantities:
    deviation: abs(atan2(obs[1], obs[0])) * 57.29578
    speed: abs(obs[2])
  labels:
    position:
      of: deviation
      edges:
      - 5.0
      - 15.0
      - 30.0
      - 60.0
      - 90.0
      - 120.0
      - 150.0
      - 170.0
      names:
      - upright
      - nearly upright
      - slightly tilted
      - tilted
      - leaning far over
      - below horizontal
      - hanging low
      - nearly hanging down
      - hanging straight down
    motion:
      of: speed
      edges:
      - 0.25
      - 1.0
      - 2.5
      - 5.0
      names:
      - still
      - moving slowly
      - swinging
      - swinging fast
      - spinning wildly
env:
  id: Pendulum-v1
  n_envs: 2
  kwargs: {}
  rescale_actions: false
ppo:
  learning_rate: 0.0003
  n_steps: 1024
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
  log_std_init: 0.0
timesteps: 1000000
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
  baseline: The pendulum is hanging straight down and still
  alpha: 0.5
