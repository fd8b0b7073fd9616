# Bluff-body drag control by a rotating cylinder (LinguaFluid/CylinderWake-v1, the lattice-Boltzmann task): a
# ladder of nine amounts of drag the body feels, over |C_P| (whole configuration). The words are ordered as
# all-mpnet-base-v2 ranks them against the goal (monotone: 1.00, 0.95, 0.94, 0.91, 0.80, 0.72, 0.71, 0.71, 0.70),
# and the edges put the steps where v1's constant actions land (|C_P| 1.2 at xi = 0 down to 0.38 at xi = 6).
task: cylinder
goal: "The body feels no drag"
template:
  format: "The body feels {amount} drag"
  quantities:
    drag: 'abs(info["C_P"])'
  labels:
    amount:
      of: drag
      edges: [0.05, 0.15, 0.25, 0.4, 0.6, 0.8, 1.0, 1.3]
      names: ["no", "almost no", "very little", "little", "some", "a lot of", "much", "heavy", "enormous"]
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
