# libbeams_image: what a figure is made of, as values: frames in memory, PNG files, the
# snapshot metric, colours, colour scales and layer names; libpng and the engine only, so
# `beams` links it without any graphics library.
add_library(beams_image STATIC
  colour_map.cpp
  image.cpp
  layers.cpp
  rgb.cpp
  snapshot.cpp
)
add_library(beams::image ALIAS beams_image)
target_include_directories(beams_image PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beams_image PUBLIC beams::engine PNG::PNG PRIVATE beams_warnings)

# libbeams_scene: the VTK scene layer on the off-screen OSMesa path (docs/rendering.md).
add_library(beams_scene STATIC
  chart.cpp
  compare_render.cpp
  draw.cpp
  glx_shim.cpp
  motion_layers.cpp
  offscreen.cpp
  scene_frame.cpp
  scene_render.cpp
  style.cpp
)
add_library(beams::scene ALIAS beams_scene)
target_include_directories(beams_scene PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${OSMESA_INCLUDE_DIR})
# libOSMesa ahead of VTK, so VTK's GL calls reach OSMesa. A program linking this library
# exports the GLX shim with -rdynamic; the drawing module exports it by its version script.
target_link_libraries(beams_scene
  PUBLIC beams::engine beams::image ${OSMESA_LIBRARY} ${VTK_LIBRARIES}
  PRIVATE beams_warnings)
target_link_options(beams_scene INTERFACE $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-rdynamic>)
vtk_module_autoinit(TARGETS beams_scene MODULES ${VTK_LIBRARIES})
