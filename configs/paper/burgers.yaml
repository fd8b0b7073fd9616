# 1D viscous Burgers control (LinguaFluid/Burgers-v0) on the paper's binned L2 template, as the paper writes it.
task: burgers
label: "paper's template"  # what the results table calls this reward (runs record it)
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
