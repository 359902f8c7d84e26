include(Catch)

# One Catch2 main shared by every test executable, compiled once.
add_library(rrbench_catch_main OBJECT catch_main.cpp)
target_link_libraries(rrbench_catch_main PUBLIC Catch2::Catch2)

# Tests mirror the library folders: tests/<folder>/<room>/*_test.cpp build rrbench_<folder>_tests.
function(rrbench_add_test_folder folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target rrbench_${folder}_tests)
  add_executable(${target} ${sources} $<TARGET_OBJECTS:rrbench_catch_main>)
  target_link_libraries(${target} PRIVATE Catch2::Catch2 rrbench_build_options ${ARGN})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    RRBENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    RRBENCH_BINARY="$<TARGET_FILE:rrbench>")
  add_dependencies(${target} rrbench)
  catch_discover_tests(${target} TEST_PREFIX "${folder}/")
endfunction()

rrbench_add_test_folder(dataset rrbench::dataset opencv_imgcodecs)
rrbench_add_test_folder(tracker rrbench::tracker rrbench::dataset)
rrbench_add_test_folder(metrics rrbench::metrics rrbench::dataset)
rrbench_add_test_folder(tools rrbench::dataset opencv_imgcodecs)
