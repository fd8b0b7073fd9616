# The cylinder task on LinguaFluid/CylinderWake-v2 with the default reward, as configs/candidates/cylinder-v2.yaml,
# exploring with state-dependent noise (gSDE) instead of noise drawn afresh each step. Why: the seed-0 policies
# of both rewards stop short of the best constant action, and under its own reward the semantic one ranks 9th of
# 12 episodes (docs/results/cylinder-v2-episode-ranking.md): the reward pulls towards the better actions, PPO did
# not get there. Per-step noise on a wake that answers to the action held over tens of steps averages out; gSDE's
# noise, drawn once per 120-step episode and applied to the policy's features, moves the held action itself.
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
  rescale_actions: true   # the policy acts in [-1, 1]; the env keeps xi in [-4, 24]
# 120-step episodes of 0.1 D/U: a rollout of 480 steps is 4 episodes; no entropy bonus; PPO as cylinder-v2.yaml
# but for the exploration. gSDE draws its noise matrix every 120 steps, once per episode. Under gSDE the action's
# std is log_std's exp times the policy's last features: -3.0 starts it at 0.24 of the unit box on v2's first
# observations (measured: 0.236-0.243 over the first 9), where cylinder-v2.yaml's -1.5 starts per-step noise at
# 0.22 (a wider start pushed both first runs to the bound: docs/results/earlier/README.md). Only the noise's
# correlation over time differs.
ppo:
  log_std_init: -3.0
  use_sde: true
  sde_sample_freq: 120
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
