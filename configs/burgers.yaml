# 1D viscous Burgers control (LinguaFluid/Burgers-v0): a ladder of nine words for how still the fluid is, on a
# log scale of the sensors' L2 norm. The words are ordered as all-mpnet-base-v2 ranks them against the goal
# (monotone: 1.00, 0.85, 0.82, 0.80, 0.54, 0.53, 0.51, 0.48, 0.34), and the rungs sit where controlled flows pass
# (L2 0.5 at the start, 0.01-0.02 at the end). 3 seeds x 1e5 steps: -4.34 against -4.07 for physical PPO (the
# paper's binned template: -5.01), docs/results/prompt-search.md. The paper's levels ("Level A".."Level E",
# "excellent", "better", "good", ...) score "good" above "Level E", so early overshoot costs little; calmness words
# with fewer rungs ("words" in configs/prompt-search/burgers.yaml) are flat over L2 > 0.2 and train to -64.6.
# Actions stay in the env's [-10, 10]: rescaling them to [-1, 1] (env.rescale_actions) was measured and hurts both
# rewards at 1e5 steps (docs/results/burgers-rescaled/).
task: burgers
goal: "The fluid is perfectly still"
template:
  format: "The fluid is {stillness}"
  quantities:
    l2: 'info["observation_l2"]'   # ||obs||_2 over the 10 sensors
  labels:
    stillness:
      of: l2
      edges: [0.015, 0.025, 0.04, 0.07, 0.12, 0.2, 0.35, 0.6]
      names: ["perfectly still", "very calm", "calm", "almost still", "rippled", "choppy", "rough", "very rough",
              "stormy"]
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
