# Fuzzing the readers (issue 10). fuzz/README.md says what each target feeds and how to run them.
#
#   blendmap_fuzz_checks         what each target does with one input (fuzz_checks.h); in every build
#   blendmap_fuzz_tests          every target over every kept input: fuzz/regressions/* and the seeds in fuzz/corpus/*
#                                (normal and sanitizer builds, with the tests)
#   blendmap-fuzz-inputs         rewrites fuzz/corpus and fuzz/regressions (with the tests)
#   fuzz_<target>                the libFuzzer executables (BLENDMAP_FUZZ=ON, clang); `ninja blendmap_fuzzers`

set(FUZZ_CHECK_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_checks.cpp
    # The preset target reads a preset exactly as `blendmap retarget --preset` does.
    ${BLENDMAP_ROOT}/app/cli/solve_options.cpp)
add_library(blendmap_fuzz_checks STATIC ${FUZZ_CHECK_SOURCES})
target_include_directories(blendmap_fuzz_checks PUBLIC ${BLENDMAP_ROOT})
target_link_libraries(blendmap_fuzz_checks PUBLIC blendmap::core blendmap::options)
if(BLENDMAP_BUILD_STUDIO)
  # Sessions are read by the studio's logic library (no window or GL context needed).
  target_link_libraries(blendmap_fuzz_checks PUBLIC blendmap::studio_logic)
  target_compile_definitions(blendmap_fuzz_checks PUBLIC BLENDMAP_FUZZ_HAS_STUDIO)
endif()

if(BLENDMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(blendmap_fuzz_tests ${CMAKE_CURRENT_SOURCE_DIR}/regression_test.cpp)
  target_link_libraries(blendmap_fuzz_tests PRIVATE blendmap_fuzz_checks GTest::gtest GTest::gtest_main)
  target_compile_definitions(blendmap_fuzz_tests PRIVATE BLENDMAP_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # The test list is read from the folders when the tests are discovered; a changed set of files rebuilds it.
  file(GLOB_RECURSE FUZZ_KEPT_INPUTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*
       ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/regression_test.cpp PROPERTIES OBJECT_DEPENDS
                                                                                      "${FUZZ_KEPT_INPUTS}")
  gtest_discover_tests(blendmap_fuzz_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

  add_executable(blendmap-fuzz-inputs ${CMAKE_CURRENT_SOURCE_DIR}/make_inputs.cpp)
  target_link_libraries(blendmap-fuzz-inputs PRIVATE blendmap_fuzz_checks blendmap_test_support)
  target_compile_definitions(blendmap-fuzz-inputs PRIVATE BLENDMAP_SOURCE_DIR="${BLENDMAP_ROOT}")
endif()

if(BLENDMAP_FUZZ)
  add_custom_target(blendmap_fuzzers)
  set(FUZZ_TARGETS obj rig_folder rig_json rig_cache take_csv take_trc take_maya take_c3d map_csv preset livelink pc2 landmarks
                   landmark_json)
  if(BLENDMAP_BUILD_STUDIO)
    list(APPEND FUZZ_TARGETS session)
  endif()
  foreach(t ${FUZZ_TARGETS})
    add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_main.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE BLENDMAP_FUZZ_TARGET="${t}")
    target_link_libraries(fuzz_${t} PRIVATE blendmap_fuzz_checks)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(blendmap_fuzzers fuzz_${t})
  endforeach()
endif()
