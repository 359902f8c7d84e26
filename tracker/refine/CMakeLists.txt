# Viewpoint model, pose refiner, mask renderer, ranker and its fitter. Uses tracker/core,
# dataset/core, dataset/render.
rrbench_add_room(tracker/refine
  ROOMS tracker/core dataset/core dataset/render
  PRIVATE opencv_ml)
