# Renders a described scene into a BOP scene folder. Uses core, bop, render.
rrbench_add_room(dataset/engine
  ROOMS dataset/core dataset/bop dataset/render
  PRIVATE Threads::Threads)
