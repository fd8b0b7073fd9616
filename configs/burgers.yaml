# 1D viscous Burgers control (LinguaFluid/Burgers-v0): a ladder of ten words for how still the fluid is, on a log
# scale of the sensors' L2 norm, with words chosen so that their cosines to the goal fall about in proportion to L2
# (1.00, 0.96, 0.95, 0.92, 0.90, 0.88, 0.82, 0.77, 0.60, 0.34), as the physical reward, -L2, does. 3 seeds x 1e5
# steps: -4.08 against -4.07 for physical PPO (docs/results/prompt-search.md). Before it, a ladder ordered by the
# model but with cosines that fall fast at the bottom and are flat at the top (1.00, 0.85, ..., 0.51, 0.48) trained
# to -4.34: its policies overshoot in the first steps, where a flat reward charges nothing for it. The top rung's
# edge matters: at 0.7 the policies held L2 just under it for two steps (-4.37); at 0.45 they do not. The paper's
# binned template ("Level A".."Level E", "excellent", "good", ...) trains to -5.01: its labels are not ordered for
# SBERT. Actions stay in the env's [-10, 10]: rescaling them to [-1, 1] (env.rescale_actions) was measured and hurts
# both rewards at 1e5 steps (docs/results/burgers-rescaled/).
task: burgers
label: "default"  # what the results table calls this reward (runs record it)
goal: "The fluid is perfectly still"
template:
  format: "The fluid is {stillness}"
  quantities:
    l2: 'info["observation_l2"]'   # ||obs||_2 over the 10 sensors
  labels:
    stillness:
      of: l2
      edges: [0.01, 0.015, 0.025, 0.04, 0.07, 0.12, 0.2, 0.3, 0.45]
      names: ["perfectly still", "completely still", "totally still", "almost perfectly still", "perfectly calm",
              "quite still", "calm", "mostly still", "moving", "stormy"]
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
