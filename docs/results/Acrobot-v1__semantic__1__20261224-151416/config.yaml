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
      - 3.3187371089422255
      - 3.6254544893204743
      - 3.7847977399732637
      - 3.8785831978250136
      - 3.93605985899745
      - 3.9761720573235753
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
  kind: raw
  best: null
  worst: null
  baseline: null
  alpha: 0.5
  shift: -1.0009
label: refined
