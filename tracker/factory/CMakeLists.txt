# Builds a tracker from its name and JSON config. Uses every tracker room and dataset/core.
rrbench_add_room(tracker/factory
  ROOMS tracker/core tracker/refine tracker/detect tracker/rrtrack tracker/baselines dataset/core)
