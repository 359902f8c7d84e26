# The Tracker interface, its implementations and their parts, in six rooms. Every tracker room
# uses dataset/core and dataset/render only: no tracker sees BOP files, scenarios or the generator.
add_subdirectory(core)
add_subdirectory(refine)
add_subdirectory(detect)
add_subdirectory(rrtrack)
add_subdirectory(baselines)
add_subdirectory(factory)

# Everything of tracker/, for the command line and the tests.
add_library(rrbench_tracker INTERFACE)
add_library(rrbench::tracker ALIAS rrbench_tracker)
target_link_libraries(rrbench_tracker INTERFACE rrbench::tracker_factory)
