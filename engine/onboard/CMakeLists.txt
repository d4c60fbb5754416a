# libbeams_onboard (beams::onboard): what runs on a robot, C++20 + Eigen only. Its sources
# see nothing but this folder and Eigen (the PRIVATE include below), so no scene, JSON or
# simulator header can creep in; in-tree users include "engine/onboard/x.h", installed
# users <beams/onboard/x.h> (docs/design.md "The onboard library").
set(BEAMS_ONBOARD_HEADERS
  capture.h code.h decoder.h ekf.h geometry.h least_squares.h total.h units.h)
add_library(beams_onboard STATIC
  capture.cpp
  code.cpp
  decoder.cpp
  ekf.cpp
  geometry.cpp
  least_squares.cpp
  total.cpp
)
add_library(beams::onboard ALIAS beams_onboard)
set_target_properties(beams_onboard PROPERTIES EXPORT_NAME onboard POSITION_INDEPENDENT_CODE ON)
target_include_directories(beams_onboard
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(beams_onboard PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:beams_warnings>)
