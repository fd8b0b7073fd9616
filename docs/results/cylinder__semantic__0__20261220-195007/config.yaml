task: cylinder
goal: Drag is negligible, well done, C_P^2 = 0.000
template:
  format: '{drag}, C_P^2 = {cp2:.3f}'
  quantities:
    cp2: info["C_P"] ** 2
  labels:
    drag:
      of: cp2
      edges:
      - 0.01
      - 0.05
      - 0.1
      - 0.2
      - 0.35
      names:
      - Drag is negligible, well done
      - Drag is minimal with slight resistance
      - Drag is mild but noticeable
      - Drag is moderate and affecting motion
      - Drag is strong and significantly slowing flow
      - Severe drag condition detected, flow heavily impeded
env:
  id: LinguaFluid/CylinderWake-v2
  n_envs: 1
  kwargs: {}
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
  kind: raw
  best: null
  worst: null
  baseline: null
  alpha: 0.5
