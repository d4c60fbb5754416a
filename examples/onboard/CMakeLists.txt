# A robot's positioning loop on the installed beams::onboard library, built on its own:
#   cmake -S examples/onboard -B build-example -DCMAKE_PREFIX_PATH=<beams prefix>
#   cmake --build build-example && build-example/onboard_pose docs/samples/eurobot-capture.csv
cmake_minimum_required(VERSION 3.22)
project(beams_onboard_example LANGUAGES CXX)

find_package(beams 0.1 REQUIRED)

add_executable(onboard_pose main.cpp)
target_link_libraries(onboard_pose PRIVATE beams::onboard)
