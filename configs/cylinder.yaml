# Bluff-body drag control by a rotating cylinder (LinguaFluid/CylinderWake-v1, the lattice-Boltzmann task): a
# ladder of eight amounts of drag the body feels, over |C_P| (whole configuration), contrasted with the rest state's
# sentence (xi = 0 gives |C_P| 1.11: "heavy"). Raw cosines of the upper rungs ("a lot of", "much", "heavy": 0.72,
# 0.71, 0.71 against the goal with all-mpnet-base-v2) differ by less than 0.02, where the policy starts; the contrast
# spreads them to -0.21, -0.22, -0.29 and keeps the order (no 0.29, almost no 0.13, very little 0.13, little 0.07,
# some -0.09). A ninth rung ("enormous", tried first) scored above "heavy" under the contrast and is left out: it
# would pay for spinning the wrong way.
task: cylinder
label: "default"  # what the results table calls this reward (runs record it)
goal: "The body feels no drag"
template:
  format: "The body feels {amount} drag"
  quantities:
    drag: 'abs(info["C_P"])'
  labels:
    amount:
      of: drag
      edges: [0.05, 0.15, 0.25, 0.4, 0.6, 0.8, 1.0]
      names: ["no", "almost no", "very little", "little", "some", "a lot of", "much", "heavy"]
reward_transform:
  kind: contrast
  baseline: "The body feels heavy drag"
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
