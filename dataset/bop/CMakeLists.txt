# BOP folders on disk: scenes, models, episodes, benchmark.json, results. Uses core.
rrbench_add_room(dataset/bop
  ROOMS dataset/core
  PRIVATE opencv_imgcodecs OpenEXR::OpenEXR)
