# The Embree ray tracer and the sensor models. Uses core.
rrbench_add_room(dataset/render
  ROOMS dataset/core
  PRIVATE opencv_imgcodecs embree TBB::tbb Threads::Threads)
