cmake_minimum_required(VERSION 3.22)
project(beams VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# position-independent code everywhere: the drawing module (workbench/drawing/) is a shared
# object built from the static libraries. No semantic interposition: calls inside a library
# stay direct and inlinable, as in a plain executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BEAMS_WERROR "treat warnings as errors (CI)" OFF)
option(BEAMS_SANITIZE "build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BEAMS_FUZZ "build the engine and the libFuzzer targets only (clang)" OFF)
option(BEAMS_BENCH "build the benchmarks (bench/, Google Benchmark)" ON)

# warnings for our own targets only
add_library(beams_warnings INTERFACE)
target_compile_options(beams_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12's -Wrestrict misfires on std::string concatenation inlined at -O2/-O3
# (GCC bugs 105329, 105651: "accessing 9223372036854775810 or more bytes").
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(beams_warnings INTERFACE -Wno-restrict)
endif()
if(BEAMS_WERROR)
  target_compile_options(beams_warnings INTERFACE -Werror)
endif()
if(BEAMS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis misfires on libstdc++'s <regex> under the sanitizers' instrumentation
  # ("may be used uninitialized" inside std::function; GCC documents false positives there).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(beams_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(BEAMS_FUZZ)
  # the fuzz build: engine + fuzzers, nothing that needs VTK.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(Threads REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  add_subdirectory(engine)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
if(BEAMS_BENCH)
  find_package(benchmark REQUIRED)
endif()
# the Python module (python/, docs/python.md): the system Python with numpy and pybind11;
# built when they are found unless BEAMS_PYTHON=OFF; found before VTK, whose package may
# look for a Python of its own. Not under the sanitizers: an instrumented extension cannot
# load into an uninstrumented Python.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the beams module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(Python3_FOUND AND pybind11_FOUND AND NOT BEAMS_SANITIZE)
  set(beams_python_default ON)
else()
  set(beams_python_default OFF)
endif()
option(BEAMS_PYTHON "build the Python module (pybind11 + numpy)" ${beams_python_default})
if(BEAMS_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "BEAMS_PYTHON: expected Python 3 with numpy (Python3_EXECUTABLE=${Python3_EXECUTABLE}) and "
                      "pybind11's CMake package, found Python3_FOUND=${Python3_FOUND} pybind11_FOUND=${pybind11_FOUND}")
endif()
# off-screen rendering (docs/rendering.md): Debian's VTK 9.1 config needs MPI::MPI_C first,
# and every VTK module in ONE find_package call (a second one replaces VTK_LIBRARIES).
find_package(PNG REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor FiltersSources FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  RenderingContext2D RenderingContextOpenGL2 ChartsCore ViewsContext2D
  InteractionStyle)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

enable_testing()

add_subdirectory(engine)
add_subdirectory(workbench)
add_subdirectory(tests)
if(BEAMS_PYTHON)
  add_subdirectory(python)
endif()
if(BEAMS_BENCH)
  add_subdirectory(bench)
endif()
