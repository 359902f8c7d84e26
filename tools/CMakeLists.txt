# The rrbench command line: one binary, one subcommand per file. Uses every room.
rrbench_declare_room(tools
  ROOMS dataset/core dataset/bop dataset/render dataset/annotation dataset/engine dataset/scenarios dataset/generator
        tracker/core tracker/refine tracker/rrtrack tracker/baselines tracker/factory metrics)
file(GLOB RRBENCH_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rrbench ${RRBENCH_TOOLS_SOURCES})
target_link_libraries(rrbench PRIVATE rrbench::tracker rrbench::dataset rrbench::metrics CLI11::CLI11 rrbench_build_options
                                      ${CMAKE_DL_LIBS})
# Tracker plugins (tools/tracker_plugins.h) are linked against this program: its symbols are
# exported (-rdynamic), so a plugin uses the rrbench code and the TrackerRegistry of the process.
set_target_properties(rrbench PROPERTIES ENABLE_EXPORTS ON)
