# the Python module `beams` (docs/python.md): pybind11 and numpy over the engine and the
# writers of the `beams` commands. It sits in build/python/ and installs into
# BEAMS_PYTHON_INSTALL_DIR under the prefix. Like `beams`, it exports the beams::cli
# functions (exports.map) that the drawing module takes from its host, and looks for
# libbeams_draw.so at the build tree's and the installed place relative to itself.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
  OUTPUT_VARIABLE beams_python_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(BEAMS_PYTHON_INSTALL_DIR "${beams_python_site}" CACHE STRING
  "where `cmake --install` puts the Python module, relative to the prefix")
file(RELATIVE_PATH beams_python_draw_build "${CMAKE_CURRENT_BINARY_DIR}" "${PROJECT_BINARY_DIR}/workbench")
file(RELATIVE_PATH beams_python_draw_install "/${BEAMS_PYTHON_INSTALL_DIR}" "/${CMAKE_INSTALL_LIBDIR}/beams")

pybind11_add_module(beams_python MODULE NO_EXTRAS beams_module.cpp)
set_target_properties(beams_python PROPERTIES
  OUTPUT_NAME beams
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
target_compile_definitions(beams_python PRIVATE
  BEAMS_PYTHON_DRAWING_BUILD_RELDIR="${beams_python_draw_build}"
  BEAMS_PYTHON_DRAWING_INSTALL_RELDIR="${beams_python_draw_install}")
# every object of beams_cli: the drawing module may call any of its beams::cli functions.
target_link_libraries(beams_python PRIVATE
  -Wl,--whole-archive beams_cli -Wl,--no-whole-archive beams::cli Python3::NumPy ${CMAKE_DL_LIBS} beams_warnings)
target_link_options(beams_python PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
add_dependencies(beams_python beams_draw)
install(TARGETS beams_python LIBRARY DESTINATION ${BEAMS_PYTHON_INSTALL_DIR})

# the pytest suite (python/tests/), against this build's module and `beams`.
add_test(NAME python.Pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python.Pytest PROPERTIES TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;BEAMS_EXE=$<TARGET_FILE:beams>;BEAMS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:;BEAMS_DRAWING_MODULE=unset:")

# the module installed into a fresh prefix, imported and drawing from there.
add_test(NAME python.Installed
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${Python3_EXECUTABLE} ${BEAMS_PYTHON_INSTALL_DIR})
set_tests_properties(python.Installed PROPERTIES TIMEOUT 300
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:;BEAMS_DRAWING_MODULE=unset:;PYTHONPATH=unset:")
