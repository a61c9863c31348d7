# The fuzz targets (docs/robustness.md). Each <target>_fuzz.cc defines
# LLVMFuzzerTestOneInput and is built twice over:
#  - with CGDA_FUZZ=ON (clang; scripts/fuzz.sh): fuzz_<target>, a libFuzzer
#    executable, the whole project instrumented (fuzz_flags.cmake);
#  - with the tests (any compiler): fuzz_replay_<target>, which runs the
#    target once on each seed of corpus/<target>/ and each saved crash of
#    regressions/<target>/; ctest runs it as fuzz.replay.<target>.
set(CGDA_FUZZ_TARGETS config demonstration action_model urdf world cdr deep)

function(cgda_fuzz_links exe target)
  target_link_libraries(${exe} PRIVATE cgda cgda_warnings)
  target_compile_definitions(${exe} PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(target STREQUAL "cdr")
    target_link_libraries(${exe} PRIVATE cgda_dds cgda_dds_robot_core fmt::fmt)
    # world_commands.h: the robot side's check of a command (private to cgda_dds).
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/framework/dds/src)
  elseif(target STREQUAL "world")
    target_link_libraries(${exe} PRIVATE cgda_simbody_core)
    add_dependencies(${exe} cgda_plugin_simbody)  # and, through it, the object plugins
  endif()
endfunction()

foreach(_target IN LISTS CGDA_FUZZ_TARGETS)
  set(_src ${CMAKE_CURRENT_SOURCE_DIR}/${_target}_fuzz.cc)
  if(CGDA_FUZZ)
    add_executable(fuzz_${_target} ${_src})
    target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
    cgda_fuzz_links(fuzz_${_target} ${_target})
  endif()
  if(CGDA_BUILD_TESTS)
    add_executable(fuzz_replay_${_target} ${_src} replay_main.cc)
    cgda_fuzz_links(fuzz_replay_${_target} ${_target})
    set(_inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_target})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_target})
      list(APPEND _inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_target})
    endif()
    add_test(NAME fuzz.replay.${_target} COMMAND fuzz_replay_${_target} ${_inputs})
    set_tests_properties(fuzz.replay.${_target} PROPERTIES ENVIRONMENT "CGDA_PLUGIN_PATH=" TIMEOUT 300)
  endif()
endforeach()
