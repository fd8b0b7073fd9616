"""Research studies behind the results in docs/results/: what was tried, measured and recorded on the way to the
shipped tasks and rewards. They use the product; the product never imports them. `bench/` keeps the measurements
of the product itself.

Run each from the repository root as a module: `python -m studies.<name> --help`.

- `cylinder_geometry`, `cylinder_horizon`, `cylinder_v2_validation`: where the control cylinder sits, how long an
  episode runs, and the v2 task checked against finer lattices (docs/results/cylinder-geometry.md,
  cylinder-horizon.md).
- `cylinder_open_loop`, `cylinder_checkpoints`, `cylinder_episode_phases`, `cylinder_episode_ranking`: open-loop
  schedules, the scores of a run's checkpoints, and how trained policies spend an episode
  (docs/results/cylinder-v2-*.md); `drag_scores`: the scores they share.
- `prompt_search`: reward candidates judged per task (docs/results/prompt-search.md).
"""
