# Bluff-body drag control by a rotating cylinder (LinguaFluid/CylinderWake-v1, the lattice-Boltzmann task), on the
# paper's binned C_P^2 template, as the paper writes it.
task: cylinder
label: "paper's template"  # what the results table calls this reward (runs record it)
goal: "Drag is negligible, well done, C_P^2 = 0.000"
template:
  format: "{drag}, C_P^2 = {cp2:.3f}"
  quantities:
    cp2: 'info["C_P"] ** 2'
  labels:
    drag:
      of: cp2
      edges: [0.01, 0.05, 0.10, 0.20, 0.35]
      names: ["Drag is negligible, well done", "Drag is minimal with slight resistance",
              "Drag is mild but noticeable", "Drag is moderate and affecting motion",
              "Drag is strong and significantly slowing flow", "Severe drag condition detected, flow heavily impeded"]
env:
  id: LinguaFluid/CylinderWake-v1
  n_envs: 1
  rescale_actions: true   # the policy acts in [-1, 1]; the env keeps xi in [-4, 6] (PPO's std-1 start reaches xi = 6)
# 30-step episodes: a rollout of 512 steps is 17 episodes, so 6e4 steps make ~117 updates (2048 would make 29);
# no entropy bonus (SB3's default for continuous actions), the rest as the other tasks.
ppo:
  learning_rate: 3.0e-4
  n_steps: 512
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
timesteps: 60000
