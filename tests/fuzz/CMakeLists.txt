# The parsers' libFuzzer targets (docs/fuzzing.md). Each target writes its input to a file and
# reads it with the parser: an InputError is the expected outcome of bad input; any other
# exception, a crash, a hang, a broken property or a sanitizer finding is a bug. Seed corpora
# (and every crash input found) in corpus/<target>/.
#   RRBENCH_FUZZ=ON (clang): rrbench_fuzz_<target>, a libFuzzer binary (scripts/fuzz runs them).
#   otherwise, with tests:   rrbench_fuzz_replay_<target>, the same source with replay_main.cpp,
#                            feeding its whole corpus; CTest fuzz_replay/<target>.
set(fuzz_libraries_results_csv rrbench::dataset_bop)
set(fuzz_libraries_results_jsonl rrbench::dataset_bop)
set(fuzz_libraries_scene_camera rrbench::dataset_bop)
set(fuzz_libraries_scene_gt rrbench::dataset_bop)
set(fuzz_libraries_scene_gt_info rrbench::dataset_bop)
set(fuzz_libraries_episodes rrbench::dataset_bop)
set(fuzz_libraries_benchmark rrbench::dataset_bop)
set(fuzz_libraries_preset rrbench::dataset_scenarios)
set(fuzz_libraries_scenario_script rrbench::dataset_scenarios)
set(fuzz_libraries_tracker_config rrbench::tracker_factory)
set(fuzz_libraries_ply rrbench::dataset_core opencv_imgcodecs)
set(fuzz_libraries_mesh rrbench::dataset_core opencv_imgcodecs)
set(RRBENCH_FUZZ_TARGETS results_csv results_jsonl scene_camera scene_gt scene_gt_info episodes benchmark
                         preset scenario_script tracker_config ply mesh)

set(fuzz_all_targets)
foreach(target IN LISTS RRBENCH_FUZZ_TARGETS)
  if(RRBENCH_FUZZ)
    set(executable rrbench_fuzz_${target})
    add_executable(${executable} fuzz_${target}.cpp)
    target_link_options(${executable} PRIVATE -fsanitize=fuzzer)
  else()
    set(executable rrbench_fuzz_replay_${target})
    add_executable(${executable} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay/${target} COMMAND ${executable} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
  target_link_libraries(${executable} PRIVATE ${fuzz_libraries_${target}} rrbench_build_options)
  target_compile_definitions(${executable} PRIVATE RRBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND fuzz_all_targets ${executable})
endforeach()
# cmake --build build-fuzz --target rrbench_fuzz: every fuzz target and nothing else.
if(RRBENCH_FUZZ)
  add_custom_target(rrbench_fuzz DEPENDS ${fuzz_all_targets})
endif()
