# A pendulum reward candidate: the default's words (configs/pendulum.yaml) with the goal-baseline projection
# (VLM-RM, Rocamonde et al. 2023) against the rest state's sentence instead of the contrast. On a 181 x 81 grid of
# (theta, theta_dot) with all-mpnet-base-v2 it scores the goal's own sentence highest (1.0) and the rest state
# lowest; the contrast scores "nearly upright and swinging" above the goal (+0.203 against +0.170). alpha = 0.75:
# grid Kendall tau 0.58 (alpha 0.5: 0.46; alpha 1.0 puts "nearly upright and spinning wildly" second).
# Trained 3 seeds x 1e6 against the default: docs/results/prompt-search.md.
task: pendulum
goal: "The pendulum is upright and still"
template:
  format: "The pendulum is {position} and {motion}"
  quantities:
    deviation: "abs(atan2(obs[1], obs[0])) * 57.29578"   # degrees from upright; obs = (cos theta, sin theta, theta_dot)
    speed: "abs(obs[2])"                                # rad/s
  labels:
    position:
      of: deviation
      edges: [5, 15, 30, 60, 90, 120, 150, 170]
      names: ["upright", "nearly upright", "slightly tilted", "tilted", "leaning far over", "below horizontal",
              "hanging low", "nearly hanging down", "hanging straight down"]
    motion:
      of: speed
      edges: [0.25, 1.0, 2.5, 5.0]
      names: ["still", "moving slowly", "swinging", "swinging fast", "spinning wildly"]
reward_transform:
  kind: projection
  baseline: "The pendulum is hanging straight down and still"
  alpha: 0.75
env:
  id: Pendulum-v1
  n_envs: 1
ppo:
  learning_rate: 3.0e-4
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
timesteps: 1000000
