add_subdirectory(render)
add_subdirectory(tune)

# the command-line program `beams` (CLI11) over the engine.
add_library(beams_cli STATIC
  cli_common.cpp
  cmd_codes.cpp
  cmd_decode.cpp
  cmd_locate.cpp
  cmd_map.cpp
  cmd_optimize.cpp
  cmd_render.cpp
  cmd_simulate.cpp
  cmd_snapshot.cpp
  cmd_study.cpp
  cmd_track.cpp
  cmd_triangulate.cpp
  cmd_tune.cpp
  progress.cpp
  watch.cpp
)
add_library(beams::cli ALIAS beams_cli)
target_include_directories(beams_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beams_cli PUBLIC beams::engine beams::scene beams::tune CLI11::CLI11 fmt::fmt PRIVATE beams_warnings)

add_executable(beams main.cpp)
target_link_libraries(beams PRIVATE beams::cli beams_warnings)
