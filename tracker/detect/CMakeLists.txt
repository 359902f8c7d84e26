# Whole-frame object detection for recovery (LINE-MOD templates from online anchors). Uses
# dataset/core; OpenCV's rgbd module (cv::linemod) is private to it.
rrbench_add_room(tracker/detect
  ROOMS dataset/core
  PRIVATE opencv_rgbd)
