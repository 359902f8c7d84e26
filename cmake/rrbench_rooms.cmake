# Rooms: each sub-folder of dataset/ and tracker/ (and metrics/, tools/) is one room. A room is one
# CMake target whose links name the rooms it may use; that list is also the table the include
# check (tests/check_includes.cmake, run by CTest) enforces against every #include of the room.

# rrbench_declare_room(<folder> [ROOMS <folder>...])
# Records that the files of <folder> may include headers of <folder> and of ROOMS (and, through
# them, of the rooms those use).
function(rrbench_declare_room folder)
  cmake_parse_arguments(ARG "" "" "ROOMS" ${ARGN})
  set_property(GLOBAL APPEND PROPERTY RRBENCH_ROOMS ${folder})
  string(REPLACE "/" "_" name "${folder}")
  set_property(GLOBAL PROPERTY RRBENCH_ROOM_USES_${name} ${ARG_ROOMS})
endfunction()

# The library target of a room folder: dataset/core -> rrbench_dataset_core (rrbench::dataset_core).
function(rrbench_room_target folder out)
  string(REPLACE "/" "_" name "${folder}")
  set(${out} rrbench::${name} PARENT_SCOPE)
endfunction()

# rrbench_add_room(<folder> [ROOMS <folder>...] [PUBLIC <lib>...] [PRIVATE <lib>...])
# One static library of the folder's *.cpp, linking the libraries of ROOMS publicly.
function(rrbench_add_room folder)
  cmake_parse_arguments(ARG "" "" "ROOMS;PUBLIC;PRIVATE" ${ARGN})
  rrbench_declare_room(${folder} ROOMS ${ARG_ROOMS})
  string(REPLACE "/" "_" name "${folder}")
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(rrbench_${name} ${sources})
  add_library(rrbench::${name} ALIAS rrbench_${name})
  # Installed as rrbench::${name} with its headers under include/rrbench/${folder}/ (cmake/install.cmake).
  set_target_properties(rrbench_${name} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY RRBENCH_ROOM_TARGETS rrbench_${name})
  target_include_directories(rrbench_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rrbench>)
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rrbench/${folder})
  set(room_targets)
  foreach(room IN LISTS ARG_ROOMS)
    rrbench_room_target(${room} room_target)
    list(APPEND room_targets ${room_target})
  endforeach()
  target_link_libraries(rrbench_${name}
    PUBLIC ${room_targets} ${ARG_PUBLIC}
    PRIVATE rrbench_build_options ${ARG_PRIVATE})
endfunction()
