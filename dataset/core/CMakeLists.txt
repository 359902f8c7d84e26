# Value types and helpers every other room uses. Uses no other room.
rrbench_add_room(dataset/core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc nlohmann_json::nlohmann_json
  PRIVATE opencv_imgcodecs assimp::assimp)
