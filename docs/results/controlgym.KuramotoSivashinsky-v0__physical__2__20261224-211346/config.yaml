task: controlgym.KuramotoSivashinsky-v0
goal: null
template: null
env:
  id: controlgym/KuramotoSivashinsky-v0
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
  shift: 0.0
reward_parts:
- weight: 0.03674
  goal: The effort is at its target
  template:
    format: The effort is {effort_words}
    quantities:
      effort_words_value: abs(mean(action ** 2) - (0.0))
    labels:
      effort_words:
        of: effort_words_value
        edges:
        - 0.21717656052824694
        - 0.26551721548734203
        - 0.3088558649179568
        - 0.34921344722857744
        - 0.39466851606639897
        - 0.4523842254965143
        names:
        - at its target
        - very near its target
        - near its target
        - fairly near its target
        - fairly far from its target
        - far from its target
        - very far from its target
  reward_transform:
    kind: contrast
    best: null
    worst: null
    baseline: The effort is very far from its target
    alpha: 0.5
    shift: 0.0
- weight: 0.9633
  goal: The energy is at its target
  template:
    format: The energy is {energy_words}
    quantities:
      energy_words_value: abs(info["energy"] - (0.0))
    labels:
      energy_words:
        of: energy_words_value
        edges:
        - 2.5889685542332392
        - 3.4387867073390406
        - 5.148305546750757
        - 7.716280126687583
        - 11.957776515467897
        - 21.71322087757279
        names:
        - at its target
        - very near its target
        - near its target
        - fairly near its target
        - fairly far from its target
        - far from its target
        - very far from its target
  reward_transform:
    kind: contrast
    best: null
    worst: null
    baseline: The energy is very far from its target
    alpha: 0.5
    shift: 0.0
label: refined, weighted parts
