# libbeams_draw.so: the drawing module (drawing.h, docs/rendering.md "The drawing module"),
# opened by `beams` with dlopen when a command draws. It sits next to the executable in the
# build tree and in <libdir>/beams when installed; it exports its entry table and the GLX
# shim only, and takes the beams::cli functions from the executable (host.list).
add_library(beams_draw MODULE
  module.cpp
  render_command.cpp
  tune_command.cpp
)
target_link_libraries(beams_draw PRIVATE beams::scene beams::tune CLI11::CLI11 fmt::fmt beams_warnings)
target_link_options(beams_draw PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
set_target_properties(beams_draw PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/workbench
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
install(TARGETS beams_draw LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/beams)
