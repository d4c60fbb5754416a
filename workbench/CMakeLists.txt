add_subdirectory(render)
add_subdirectory(tune)
add_subdirectory(drawing)

# the command-line program `beams` (CLI11) over the engine. It links no graphics library:
# the commands that draw call into the drawing module (drawing/drawing.h), found at run time
# next to the executable or at BEAMS_DRAWING_INSTALL_RELDIR from it once installed.
file(RELATIVE_PATH beams_drawing_reldir "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}/beams")
add_library(beams_cli STATIC
  cli_common.cpp
  cmd_calibrate.cpp
  cmd_codes.cpp
  cmd_decode.cpp
  cmd_locate.cpp
  cmd_map.cpp
  cmd_optimize.cpp
  cmd_render.cpp
  cmd_scene.cpp
  cmd_simulate.cpp
  cmd_snapshot.cpp
  cmd_study.cpp
  cmd_track.cpp
  cmd_triangulate.cpp
  cmd_tune.cpp
  drawing/loader.cpp
  triangulate_batch.cpp
  progress.cpp
  watch.cpp
)
add_library(beams::cli ALIAS beams_cli)
target_include_directories(beams_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(beams_cli PRIVATE BEAMS_DRAWING_INSTALL_RELDIR="${beams_drawing_reldir}")
target_link_libraries(beams_cli PUBLIC beams::engine beams::image CLI11::CLI11 fmt::fmt ${CMAKE_DL_LIBS} PRIVATE beams_warnings)

add_executable(beams main.cpp)
target_link_libraries(beams PRIVATE beams::cli beams_warnings)
target_link_options(beams PRIVATE "-Wl,--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/drawing/host.list")
set_target_properties(beams PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/drawing/host.list)
add_dependencies(beams beams_draw)
install(TARGETS beams RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
