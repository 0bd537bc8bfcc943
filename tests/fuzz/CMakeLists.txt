# libFuzzer targets (issue 8): the scenario parser, the dump reader, the
# checkpoint reader with the backends' restore(). Built only with clang and
# -DTRAYSEG_FUZZ=ON (the "fuzz" preset of CMakePresets.json); .ci/run runs
# each for a bounded time. The code under test is compiled here again with
# coverage instrumentation and ASan + UBSan.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TRAYSEG_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "or the preset 'fuzz'; this is ${CMAKE_CXX_COMPILER_ID}")
endif()

set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)
# The physics is compiled whole, from the list of the trayseg_physics target
# (physics/CMakeLists.txt), so a new or split physics file cannot be missed.
get_target_property(physics_sources trayseg_physics SOURCES)
list(TRANSFORM physics_sources PREPEND ${PROJECT_SOURCE_DIR}/physics/)
add_library(trayseg_fuzz_lib STATIC
  ${PROJECT_SOURCE_DIR}/app/io/scenario.cpp
  ${PROJECT_SOURCE_DIR}/app/setup/scenario_checks.cpp
  ${PROJECT_SOURCE_DIR}/app/io/dump.cpp
  ${PROJECT_SOURCE_DIR}/app/io/checkpoint.cpp
  ${PROJECT_SOURCE_DIR}/app/driver/guard.cpp
  ${physics_sources}
)
target_compile_options(trayseg_fuzz_lib PUBLIC ${fuzz_flags})
target_compile_definitions(trayseg_fuzz_lib PRIVATE TRAYSEG_VERSION="${PROJECT_VERSION}")
target_include_directories(trayseg_fuzz_lib PUBLIC
  ${PROJECT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(trayseg_fuzz_lib PUBLIC tomlplusplus::tomlplusplus box2d::box2d hwy::hwy Threads::Threads)
# As in physics/CMakeLists.txt: the SIMD step has no fused multiply-add.
set_source_files_properties(${PROJECT_SOURCE_DIR}/physics/reference/first_half_lanes.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_link_options(trayseg_fuzz_lib PUBLIC -fsanitize=address,undefined)

foreach(t scenario dump checkpoint)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE trayseg_fuzz_lib)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
