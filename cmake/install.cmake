# `cmake --install`: the room libraries, their headers (include/rrbench/<folder>/), the rrbench
# program, and the CMake package rrbenchConfig.cmake + rrbenchConfigVersion.cmake, so that
#   find_package(rrbench 0.1 REQUIRED)
# gives rrbench::dataset, rrbench::tracker and rrbench::metrics (and each room, rrbench::tracker_core,
# ...), rrbench::plugin (headers and their public dependencies only, for tracker plugins loaded by
# the rrbench program) and rrbench::rrbench (the program). examples/custom_tracker uses them.
include(CMakePackageConfigHelpers)

set_target_properties(rrbench_dataset PROPERTIES EXPORT_NAME dataset)
set_target_properties(rrbench_tracker PROPERTIES EXPORT_NAME tracker)
set_target_properties(rrbench_build_options PROPERTIES EXPORT_NAME build_options)

# A plugin compiles against the headers and resolves rrbench's symbols from the program that
# loads it (tools/CMakeLists.txt exports them), so it links no rrbench library.
add_library(rrbench_plugin INTERFACE)
add_library(rrbench::plugin ALIAS rrbench_plugin)
set_target_properties(rrbench_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(rrbench_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rrbench>)
target_link_libraries(rrbench_plugin INTERFACE Eigen3::Eigen opencv_core opencv_imgproc nlohmann_json::nlohmann_json)

get_property(room_targets GLOBAL PROPERTY RRBENCH_ROOM_TARGETS)
install(TARGETS ${room_targets} rrbench_dataset rrbench_tracker rrbench_build_options rrbench_plugin rrbench
  EXPORT rrbenchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(RRBENCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rrbench)
install(EXPORT rrbenchTargets NAMESPACE rrbench:: DESTINATION ${RRBENCH_CMAKE_DIR})
configure_package_config_file(cmake/rrbenchConfig.cmake.in ${PROJECT_BINARY_DIR}/rrbenchConfig.cmake
  INSTALL_DESTINATION ${RRBENCH_CMAKE_DIR})
# 0.x: a minor version may break the interface (and the plugin ABI), so only the same minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rrbenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rrbenchConfig.cmake ${PROJECT_BINARY_DIR}/rrbenchConfigVersion.cmake
  DESTINATION ${RRBENCH_CMAKE_DIR})
