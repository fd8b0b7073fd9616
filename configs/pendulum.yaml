# Gymnasium Pendulum-v1 on a semantic reward that swings up: the default. The paper's numeric template
# (configs/paper/pendulum.yaml) makes hanging still score above 96% of the state box, and PPO learns to hang still.
# Here the state is written in words (how far from upright, how fast), and the reward contrasts the goal sentence
# with the rest state's: r = cos(goal, s) - cos("hanging straight down and still", s). The prompt lab judges it `ok`
# (hanging still scores below every other state); it writes at most 45 distinct sentences, so after the first few
# rollouts every reward is a cache hit. Search, probes and seeds: docs/results/prompt-search.md.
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
  kind: contrast
  baseline: "The pendulum is hanging straight down and still"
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
