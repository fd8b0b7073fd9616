task: burgers
goal: The fluid is perfectly still
template:
  format: The fluid is {stillness}
  quantities:
    l2: info["observation_l2"]
  labels:
    stillness:
      of: l2
      edges:
      - 0.015
      - 0.025
      - 0.04
      - 0.07
      - 0.12
      - 0.2
      - 0.35
      - 0.6
      names:
      - perfectly still
      - very calm
      - calm
      - almost still
      - rippled
      - choppy
      - rough
      - very rough
      - stormy
env:
  id: LinguaFluid/Burgers-v0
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
