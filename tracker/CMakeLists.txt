# The Tracker interface, its implementations and their parts (refiner, viewpoint model, mask
# renderer, ranker). Depends on dataset's data model and renderer only.
file(GLOB RRBENCH_TRACKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rrbench_tracker ${RRBENCH_TRACKER_SOURCES})
add_library(rrbench::tracker ALIAS rrbench_tracker)
target_include_directories(rrbench_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rrbench_tracker
  PUBLIC rrbench::dataset
  PRIVATE rrbench_build_options opencv_imgproc opencv_ml)
