# Scenario scripts and the per-family builders of scene descriptions. Uses core, bop, render, annotation, engine.
rrbench_add_room(dataset/scenarios
  ROOMS dataset/core dataset/bop dataset/render dataset/annotation dataset/engine)
target_compile_definitions(rrbench_dataset_scenarios PRIVATE RRBENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
