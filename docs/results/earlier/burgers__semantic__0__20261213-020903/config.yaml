task: burgers
goal: Level A L2 = 0.00
template:
  format: '{level} L2 = {l2:.2f}'
  quantities:
    l2: info["observation_l2"]
  labels:
    level:
      of: l2
      edges:
      - 0.2
      - 0.3
      - 0.4
      - 0.5
      - 0.6
      - 0.7
      - 0.8
      - 0.9
      - 1.0
      - 1.1
      names:
      - Level A
      - Level B
      - Level C
      - Level D
      - Level E
      - excellent
      - better
      - good
      - normal
      - bad
      - collapse
env:
  id: LinguaFluid/Burgers-v0
  n_envs: 1
  kwargs: {}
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
