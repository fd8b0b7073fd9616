# 1D viscous Burgers control (LinguaFluid/Burgers-v0) on the paper's binned L2 template (the prompt lab finds no
# better: docs/results/prompt-search.md). Actions stay in the env's [-10, 10]: rescaling them to [-1, 1]
# (env.rescale_actions) was measured and hurts both rewards at 1e5 steps (physical -18.8 vs -4.1, semantic -52.8 vs
# -4.7; docs/results/burgers-rescaled/): PPO's std-1 exploration then spans the whole box, drives the field hard,
# and still has not narrowed at 1e5 steps. Exploring a tenth of the box is the right start for this task.
task: burgers
goal: "Level A L2 = 0.00"
template:
  format: "{level} L2 = {l2:.2f}"
  quantities:
    l2: 'info["observation_l2"]'   # ||obs||_2 over the 10 sensors
  labels:
    level:
      of: l2
      edges: [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]
      names: ["Level A", "Level B", "Level C", "Level D", "Level E", "excellent", "better", "good", "normal",
              "bad", "collapse"]
env:
  id: LinguaFluid/Burgers-v0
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
