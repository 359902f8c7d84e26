# The data model and everything that makes or reads episodes, in six rooms. The links are the data
# flow: core <- bop, render <- engine <- scenarios <- generator; render never sees bop.
add_subdirectory(core)
add_subdirectory(bop)
add_subdirectory(render)
add_subdirectory(annotation)
add_subdirectory(engine)
add_subdirectory(scenarios)
add_subdirectory(generator)

# Everything of dataset/, for the command line and the tests.
add_library(rrbench_dataset INTERFACE)
add_library(rrbench::dataset ALIAS rrbench_dataset)
target_link_libraries(rrbench_dataset INTERFACE
  rrbench::dataset_core rrbench::dataset_bop rrbench::dataset_render rrbench::dataset_annotation rrbench::dataset_engine
  rrbench::dataset_scenarios rrbench::dataset_generator)
