# Proposed by `linguafluid prompts propose` for CartPole-v1: rank 1 of 39 candidates
# (3 words by quantiles, goal, raw; verdict ok).
# Train it: linguafluid train --config docs/results/proposals/CartPole-v1-obs-own-reward/config.yaml --local
label: 'proposal #1'
goal: The pole stands upright on the cart
template:
  format: The observation 0 is {obs_0_words}, the observation 1 is {obs_1_words}, the observation 2 is {obs_2_words} and the
    observation 3 is {obs_3_words}
  quantities:
    obs_0_words_value: obs[0]
    obs_1_words_value: obs[1]
    obs_2_words_value: obs[2]
    obs_3_words_value: obs[3]
  labels:
    obs_0_words:
      of: obs_0_words_value
      edges:
      - -0.03828129544854164
      - 0.04254358261823651
      names:
      - low
      - moderate
      - high
    obs_1_words:
      of: obs_1_words_value
      edges:
      - -0.38399279117584234
      - 0.3932715555032093
      names:
      - low
      - moderate
      - high
    obs_2_words:
      of: obs_2_words_value
      edges:
      - -0.050043094903230695
      - 0.047260520358880356
      names:
      - low
      - moderate
      - high
    obs_3_words:
      of: obs_3_words_value
      edges:
      - -0.6235082745552063
      - 0.5974754293759662
      names:
      - low
      - moderate
      - high
reward_transform:
  kind: raw
  alpha: 0.5
  shift: 0.0
env:
  id: CartPole-v1
  n_envs: 8
ppo:
  learning_rate: 0.001
  n_steps: 32
  batch_size: 256
  n_epochs: 20
  gamma: 0.98
  gae_lambda: 0.8
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch:
  - 64
  - 64
  log_std_init: 0.0
  use_sde: false
  sde_sample_freq: -1
timesteps: 100000
