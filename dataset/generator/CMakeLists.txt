# The benchmark generator and its contact sheets. Uses every other dataset room.
rrbench_add_room(dataset/generator
  ROOMS dataset/core dataset/bop dataset/render dataset/annotation dataset/engine dataset/scenarios)
