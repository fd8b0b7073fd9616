task: Acrobot-v1
goal: The tip height is at its target
template:
  format: The tip height is {tip_height_words}
  quantities:
    tip_height_words_value: abs(-obs[0] - (obs[0]*obs[2] - obs[1]*obs[3]) - (2.0))
  labels:
    tip_height_words:
      of: tip_height_words_value
      edges:
      - 0.08135525885692789
      - 0.32542103542771156
      - 0.732197329712351
      - 1.3016841417108462
      - 2.0338814714231974
      - 2.928789318849404
      names:
      - at its target
      - very near its target
      - near its target
      - fairly near its target
      - fairly far from its target
      - far from its target
      - very far from its target
env:
  id: Acrobot-v1
  imports: []
  n_envs: 16
  kwargs: {}
  rescale_actions: false
  workers: []
ppo:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 64
  n_epochs: 4
  gamma: 0.99
  gae_lambda: 0.94
  clip_range: 0.2
  ent_coef: 0.0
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
  normalize: true
timesteps: 1000000
embedder:
  url: http://127.0.0.1:8100
  model: all-mpnet-base-v2
  timeout_s: 30.0
  retry_for_s: 60.0
eval_episodes: 100
reward_transform:
  kind: projection
  best: null
  worst: null
  baseline: The tip height is very far from its target
  alpha: 0.5
  shift: -0.983
label: 'proposal #19'
