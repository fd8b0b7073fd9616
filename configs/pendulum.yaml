# Gymnasium Pendulum-v1 on a semantic reward that swings up: the default since 2026-12-21. The paper's numeric
# template (configs/paper/pendulum.yaml) makes hanging still score above 96% of the state box, and PPO learns to
# hang still. Here the state is written in words (how far from upright, how fast), and VLM-RM's goal-baseline
# projection (Rocamonde et al. 2023) scores it against the goal along the direction from the rest state's sentence:
# on a 181 x 81 grid of (theta, theta_dot) with all-mpnet-base-v2 the goal's own sentence scores highest (1.0) and
# hanging still lowest; the prompt lab and POST /v1/specs/{id}/check judge it `ok`. alpha = 0.75: grid Kendall tau
# 0.58 (alpha 0.5: 0.46; alpha 1.0 puts "nearly upright and spinning wildly" second). 3 seeds x 1e6 steps return
# -141.1 +- 3.7, better on every seed than the contrast it replaced (configs/candidates/pendulum-contrast.yaml:
# -144.1 +- 1.3, judged `misaimed`). It writes at most 45 distinct sentences, so after the first few rollouts every
# reward is a cache hit. Search, probes and seeds: docs/results/prompt-search.md.
task: pendulum
label: "default"  # what the results table calls this reward (runs record it)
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
