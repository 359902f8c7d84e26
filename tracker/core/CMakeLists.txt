# The Tracker interface and helpers any tracker may use. Uses dataset/core.
rrbench_add_room(tracker/core
  ROOMS dataset/core)
