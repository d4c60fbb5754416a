# fuzz targets (tests/fuzz/fuzz_<name>.cpp). In the normal build each one is linked with
# replay_main.cpp and replays its committed corpus (corpus/<name>: hand-written seeds and
# what `make fuzz-corpus` merged in) and every regression found, as a ctest test; a missing
# corpus folder is a configure error and an empty one fails the test. With -DBEAMS_FUZZ=ON
# (clang) they are libFuzzer programs, run by `make fuzz`.
set(BEAMS_FUZZ_TARGETS scene capture decoder script)
foreach(name IN LISTS BEAMS_FUZZ_TARGETS)
  foreach(folder corpus regressions)
    if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${name})
      message(FATAL_ERROR "fuzz target ${name}: expected the folder tests/fuzz/${folder}/${name}, found none")
    endif()
  endforeach()
  if(BEAMS_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${name} PRIVATE beams::engine)
  else()
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE beams::engine)
    add_test(NAME fuzz_replay_${name}
             COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
endforeach()
# the replay itself fails on a folder that is not there.
if(NOT BEAMS_FUZZ)
  add_test(NAME fuzz_replay_missing_folder_fails COMMAND fuzz_replay_scene ${CMAKE_CURRENT_SOURCE_DIR}/corpus/no-such-target)
  set_tests_properties(fuzz_replay_missing_folder_fails PROPERTIES WILL_FAIL TRUE)
endif()
# the script reader of `beams tune` has no VTK: its one source is linked in by path.
set(script_fuzz_target fuzz_replay_script)
if(BEAMS_FUZZ)
  set(script_fuzz_target fuzz_script)
endif()
target_sources(${script_fuzz_target} PRIVATE ${PROJECT_SOURCE_DIR}/workbench/tune/script.cpp)
target_include_directories(${script_fuzz_target} PRIVATE ${PROJECT_SOURCE_DIR})
