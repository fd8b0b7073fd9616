"""The trainer's vector envs, each behind SB3's VecEnv interface: the task's workers over Zenoh (`remote`:
`RemoteVecEnv`, which reads their replies through `replies`), the same vector env in-process (`in_process`:
`LocalVecEnv`), what both refuse of SB3's per-env interface (`base`), and actions in [-1, 1] (`unit_actions`).
`linguafluid.trainer.envs.make_vec_env` picks and stacks them for a run; the semantic reward wraps the stack
(`linguafluid.trainer.reward.SemanticRewardVecEnv`)."""
