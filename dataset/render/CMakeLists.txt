# The Embree ray tracer and the sensor models. Uses core (and bop for GtInfo, until it moves to core).
rrbench_add_room(dataset/render
  ROOMS dataset/core dataset/bop
  PRIVATE opencv_imgcodecs embree TBB::tbb Threads::Threads)
