# Proposed by `linguafluid prompts propose` for InvertedDoublePendulum-v5: rank 96 of 104 candidates
# (info numbers: 5 words by quantiles, goal, raw; verdict weak).
# Train it: linguafluid train --config runs/idp/refine/round-0/configs/rank-96.yaml --local
label: 'proposal #96'
goal: The double pendulum stands upright and still on the cart
template:
  format: The reward survive is {reward_survive_words}
  quantities:
    reward_survive_words_value: info["reward_survive"]
  labels:
    reward_survive_words:
      of: reward_survive_words_value
      edges:
      - 0.0
      - 10.0
      names:
      - very low
      - moderate
      - very high
reward_transform:
  kind: raw
  alpha: 0.5
  shift: 0.0
embedder:
  model: all-mpnet-base-v2
env:
  id: InvertedDoublePendulum-v5
  n_envs: 1
ppo:
  learning_rate: 0.000155454
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.8
  clip_range: 0.4
  ent_coef: 1.05057e-06
  vf_coef: 0.695929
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
