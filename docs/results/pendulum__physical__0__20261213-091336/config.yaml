task: pendulum
goal: The state is at angle = 0.00, theta_dot = 0.00
template:
  format: The state is at angle = {theta:.2f}, theta_dot = {theta_dot:.2f}
  quantities:
    theta: atan2(obs[1], obs[0])
    theta_dot: obs[2]
  labels: {}
env:
  id: Pendulum-v1
  n_envs: 1
  kwargs: {}
  rescale_actions: false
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
