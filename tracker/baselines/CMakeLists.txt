# Baseline trackers. Uses tracker/core, tracker/refine, dataset/core.
rrbench_add_room(tracker/baselines
  ROOMS tracker/core tracker/refine dataset/core)
