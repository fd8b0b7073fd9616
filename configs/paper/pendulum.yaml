# Gymnasium Pendulum-v1 on the paper's semantic reward, exactly as the paper writes it (reproduction). It trains a
# policy that hangs still at the bottom: see docs/results/prompt-search.md; configs/pendulum.yaml is the default.
task: pendulum
label: "paper's template"  # what the results table calls this reward (runs record it)
goal: "The state is at angle = 0.00, theta_dot = 0.00"
template:
  format: "The state is at angle = {theta:.2f}, theta_dot = {theta_dot:.2f}"
  quantities:
    theta: "atan2(obs[1], obs[0])"   # obs = (cos theta, sin theta, theta_dot)
    theta_dot: "obs[2]"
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
