# RRTrack and its own parts. Uses tracker/core, tracker/refine, tracker/detect, dataset/core,
# dataset/render.
rrbench_add_room(tracker/rrtrack
  ROOMS tracker/core tracker/refine tracker/detect dataset/core dataset/render
  PRIVATE opencv_video)
