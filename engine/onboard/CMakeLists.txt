# libbeams_onboard (beams::onboard): what runs on a robot, C++20 + Eigen only. Its sources
# see nothing but this folder and Eigen (the PRIVATE include below), so no scene, JSON or
# simulator header can creep in; in-tree users include "engine/onboard/x.h", installed
# users <beams/onboard/x.h> (docs/design.md "The onboard library").
set(BEAMS_ONBOARD_HEADERS
  calibration.h capture.h code.h decoder.h ekf.h geometry.h least_squares.h total.h units.h)
add_library(beams_onboard STATIC
  calibration.cpp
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
target_compile_features(beams_onboard PUBLIC cxx_std_20)
# a sanitizer build's library holds calls into the sanitizers' runtime, so whoever links it
# (examples/onboard against the installed package, among others) links that runtime too.
if(BEAMS_SANITIZE)
  target_link_options(beams_onboard INTERFACE -fsanitize=address,undefined)
endif()

# the package: `find_package(beams)` gives beams::onboard (docs/design.md "Using the onboard
# library"); the headers go to <prefix>/include/beams/onboard/.
include(CMakePackageConfigHelpers)
install(TARGETS beams_onboard EXPORT beamsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${BEAMS_ONBOARD_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/beams/onboard)
set(beams_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/beams)
install(EXPORT beamsTargets NAMESPACE beams:: DESTINATION ${beams_cmake_dir})
configure_package_config_file(beamsConfig.cmake.in ${PROJECT_BINARY_DIR}/beamsConfig.cmake
  INSTALL_DESTINATION ${beams_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/beamsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/beamsConfig.cmake ${PROJECT_BINARY_DIR}/beamsConfigVersion.cmake
  DESTINATION ${beams_cmake_dir})
