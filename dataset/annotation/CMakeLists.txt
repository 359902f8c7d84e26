# Episodes, lost-reappear events and visibility of a BOP split, from its ground truth. Uses core,
# bop, render.
rrbench_add_room(dataset/annotation
  ROOMS dataset/core dataset/bop dataset/render
  PRIVATE opencv_imgcodecs)
