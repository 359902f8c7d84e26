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

# The rooms' include boundaries (cmake/check_includes.cmake) against the table of the
# rrbench_declare_room calls, written here after every room is declared.
get_property(rooms GLOBAL PROPERTY RRBENCH_ROOMS)
set(room_table "set(RRBENCH_ROOMS \"${rooms}\")\n")
foreach(room IN LISTS rooms)
  string(REPLACE "/" "_" name "${room}")
  get_property(uses GLOBAL PROPERTY RRBENCH_ROOM_USES_${name})
  string(APPEND room_table "set(RRBENCH_ROOM_USES_${name} \"${uses}\")\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/rrbench_rooms_table.cmake "${room_table}")
add_test(NAME architecture/include_boundaries
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTABLE=${PROJECT_BINARY_DIR}/rrbench_rooms_table.cmake
          -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)

# The fuzz targets' corpus replays, fuzz_replay/<target> (with RRBENCH_FUZZ=ON the top level adds
# the folder for the libFuzzer binaries instead).
if(NOT RRBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
