# Proposed by `linguafluid prompts propose` for CartPole-v1: rank 1 of 39 candidates
# (7 words by range, goal, projection; verdict ok).
# Train it: linguafluid train --config docs/results/proposals/CartPole-v1-obs/config.yaml --local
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
      - -0.12295011963163102
      - -0.07316072902509144
      - -0.02337133841855185
      - 0.026418052187987734
      - 0.07620744279452732
      - 0.1259968334010669
      names:
      - extremely low
      - very low
      - low
      - moderate
      - high
      - very high
      - extremely high
    obs_1_words:
      of: obs_1_words_value
      edges:
      - -1.2694873707635064
      - -0.7643407617296492
      - -0.25919415269579216
      - 0.24595245633806506
      - 0.7510990653719225
      - 1.256245674405779
      names:
      - extremely low
      - very low
      - low
      - moderate
      - high
      - very high
      - extremely high
    obs_2_words:
      of: obs_2_words_value
      edges:
      - -0.1643394546849387
      - -0.09787525428192956
      - -0.03141105387892043
      - 0.035053146524088724
      - 0.10151734692709788
      - 0.16798154733010698
      names:
      - extremely low
      - very low
      - low
      - moderate
      - high
      - very high
      - extremely high
    obs_3_words:
      of: obs_3_words_value
      edges:
      - -1.9334243604115076
      - -1.1412004845482961
      - -0.34897660868508495
      - 0.4432472671781267
      - 1.2354711430413383
      - 2.027695018904549
      names:
      - extremely low
      - very low
      - low
      - moderate
      - high
      - very high
      - extremely high
reward_transform:
  kind: projection
  baseline: The observation 0 is extremely high, the observation 1 is extremely high, the observation 2 is extremely low and
    the observation 3 is extremely low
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
