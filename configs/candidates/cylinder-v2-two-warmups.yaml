# The default reward's v2 run (configs/candidates/cylinder-v2.yaml) trained from two warm-ups: each episode starts
# from xi0 = 0 or xi0 = 12, drawn with the env's seeded generator. Scored from the unseen xi0 = 6, it tests whether
# physical PPO's fall from xi0 = 6 as training goes on (docs/results/cylinder-v2-training.md, "Where in the episode
# the return is won and lost") comes from training on one warm-up alone.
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
  id: LinguaFluid/CylinderWake-v2
  n_envs: 1
  kwargs: {xi0: [0, 12]}   # one of the two per episode; evaluate with --env xi0=6 for the unseen one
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
