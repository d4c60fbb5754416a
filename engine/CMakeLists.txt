# libbeams_engine: scene loading, the sensor model, simulation, studies, precision maps,
# placement and tracking, on top of the onboard library (onboard/). Eigen and JSON only.
add_subdirectory(onboard)

add_library(beams_engine STATIC
  calibrate.cpp
  code_design.cpp
  enum_names.cpp
  json_reader.cpp
  number_format.cpp
  odometry.cpp
  onboard_defs.cpp
  optics.cpp
  placement.cpp
  pose.cpp
  precision_map.cpp
  scene.cpp
  scene_check.cpp
  simulate.cpp
  statistics.cpp
  study.cpp
  sweep.cpp
  thread_pool.cpp
  track.cpp
  trajectory.cpp
)
add_library(beams::engine ALIAS beams_engine)
target_include_directories(beams_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beams_engine
  PUBLIC beams::onboard Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json beams_warnings)
