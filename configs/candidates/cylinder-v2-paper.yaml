# The cylinder task on LinguaFluid/CylinderWake-v2 with the paper's binned C_P^2 template (configs/paper/cylinder.yaml),
# for the template comparison on v2; env and PPO as configs/candidates/cylinder-v2.yaml (the default reward's v2 run).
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
  id: LinguaFluid/CylinderWake-v2
  n_envs: 1
  rescale_actions: true   # the policy acts in [-1, 1]; the env keeps xi in [-4, 24]
# 120-step episodes of 0.1 D/U: a rollout of 480 steps is 4 episodes; no entropy bonus, the rest as v1's.
# The policy starts at std exp(-1.5) = 0.22 of the unit box (3.1 in xi) instead of SB3's 1 (14 in xi): at std 1
# both first runs pushed the Gaussian's mean past the upper bound by 9,600 steps (2.3 and 2.7 at 24,000, where 97%
# and 99% of the samples clip to xi = 24), which silences the noise a wide Gaussian puts on every step and leaves
# no gradient back inside (docs/results/earlier/README.md).
ppo:
  log_std_init: -1.5
  learning_rate: 3.0e-4
  n_steps: 480
  batch_size: 60
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
timesteps: 60000
