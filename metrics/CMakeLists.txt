# Pose errors, scores, events, aggregation, tables, plots, comparison. Uses dataset/core and
# dataset/bop only.
rrbench_add_room(metrics
  ROOMS dataset/core dataset/bop
  PRIVATE nanoflann::nanoflann opencv_imgcodecs TBB::tbb)
