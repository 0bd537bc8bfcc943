cmake_minimum_required(VERSION 3.25)
project(trayseg VERSION 0.1.0 LANGUAGES CXX)

# Release with optimisation unless asked otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Same bits on every x86-64 machine: no fused multiply-add contraction,
# no -ffast-math, no -march=native.
add_compile_options(-Wall -Wextra -ffp-contract=off)

# The reference backend's threads use x86's pause and time-stamp counter and
# Linux's futex where they exist; ON forces the portable fallbacks (no pause,
# steady_clock, a condition variable) to test them (physics/reference/threads.hpp).
option(TRAYSEG_PORTABLE_THREADS "use the portable fallbacks of the reference's threading" OFF)
if(TRAYSEG_PORTABLE_THREADS)
  add_compile_definitions(TRAYSEG_PORTABLE_THREADS=1)
endif()

# Every dependency comes from Debian (see .ci/setup).
find_package(Threads REQUIRED)
find_package(box2d REQUIRED)
find_package(hwy REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# The Python module (app/python; issue 22): ON when Debian's pybind11-dev
# and python3-dev are found. Built for Debian's /usr/bin/python3 when there
# is one (its python3-numpy and python3-pytest run the tests; a python3
# earlier on PATH, e.g. pyenv's, may lack them): -DPython_EXECUTABLE=...
# chooses another interpreter.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python interpreter the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(Python_FOUND AND pybind11_FOUND)
  set(trayseg_python_default ON)
else()
  set(trayseg_python_default OFF)
endif()
option(TRAYSEG_PYTHON "build the Python module of app/python (needs pybind11-dev, python3-dev)"
       ${trayseg_python_default})
if(TRAYSEG_PYTHON)
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
endif()

add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(app)

# libFuzzer targets (clang only; the "fuzz" preset): tests/fuzz/CMakeLists.txt.
option(TRAYSEG_FUZZ "build the fuzz targets of tests/fuzz (needs clang)" OFF)
if(TRAYSEG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Google Benchmark executable (benchmark/README.md); ON when Debian's
# libbenchmark-dev is installed. Not a test: ctest and CI do not run it.
find_package(benchmark QUIET)
option(TRAYSEG_BENCHMARKS "build the benchmarks of benchmark/ (needs libbenchmark-dev)" ${benchmark_FOUND})
if(TRAYSEG_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmark)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
