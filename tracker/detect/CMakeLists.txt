# Finding the object in a whole image: LINE-MOD detection from views, detections turned into poses,
# the global-descriptor template banks (offline renders, online anchors) and 2D box tracking. Uses
# tracker/core, tracker/refine, dataset/core, dataset/render; OpenCV's rgbd (cv::linemod) and tracking
# (CSRT, KCF) modules are private to it.
rrbench_add_room(tracker/detect
  ROOMS tracker/core tracker/refine dataset/core dataset/render
  PRIVATE opencv_rgbd opencv_tracking)
