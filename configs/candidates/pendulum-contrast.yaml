# A pendulum reward candidate: the default until 2026-12-21. The default's words (configs/pendulum.yaml), with the
# goal sentence contrasted with the rest state's: r = cos(goal, s) - cos("hanging straight down and still", s).
# Hanging still scores below every other state, but "nearly upright and swinging" scores above the goal's own
# sentence (+0.203 against +0.170), which the check calls `misaimed`. 3 seeds x 1e6 steps: -144.1 +- 1.3, behind
# the projection that replaced it (-141.1 +- 3.7) on every seed. docs/results/prompt-search.md.
task: pendulum
label: "contrast"  # what the results table calls this reward (runs record it)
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
