# Baseline trackers. Uses tracker/core, tracker/refine, tracker/detect, dataset/core, dataset/render;
# OpenCV's video module (cv::KalmanFilter) is private to it.
rrbench_add_room(tracker/baselines
  ROOMS tracker/core tracker/refine tracker/detect dataset/core dataset/render
  PRIVATE opencv_video)
