cmake_minimum_required(VERSION 3.25)
project(ecgrasp VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Grasp planning that exploits environmental constraints")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ECGRASP_WERROR "Treat compiler warnings as errors" OFF)
option(ECGRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ECGRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ECGRASP_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(BUILD_SHARED_LIBS "Build libecgrasp as a shared library" ON)
option(ECGRASP_PYTHON "Build the Python module (when Python 3's development files and pybind11 are found)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2, never -march=native: Debian's PCL and Eigen users must agree on alignment (PITFALLS.md).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_program(ECGRASP_CCACHE ccache)
if(ECGRASP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${ECGRASP_CCACHE}")
endif()

include(GNUInstallDirs)
include(cmake/EcgraspWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(PNG REQUIRED)  # PNGs are read with libpng itself: OpenCV lets it print its errors
# Nothing in ecgrasp needs VTK; Debian's PCL config pulls it in otherwise (PITFALLS.md).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common features segmentation search)
find_package(tinyxml2 REQUIRED)  # the hybrid automaton XML export (Debian: libtinyxml2-dev)
find_package(fcl 0.7 REQUIRED)  # motion collision checks against an OctoMap octree (libfcl-dev)
find_package(urdfdom REQUIRED)  # Debian: liburdfdom-dev, config in lib/<arch>/urdfdom/cmake
# Bullet in double precision (Debian: libbullet-dev's bullet-float64.pc, -DBT_USE_DOUBLE_PRECISION);
# its CMake config names only the single-precision libraries.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BulletFloat64 REQUIRED IMPORTED_TARGET bullet-float64)

add_subdirectory(src)
add_subdirectory(apps)

if(ECGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(ECGRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(ECGRASP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(ECGRASP_PYTHON)
  # Debian's interpreter, which python3-numpy and python3-pytest serve (not a pyenv shim).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS "/usr/bin/python3")
    set(Python3_EXECUTABLE "/usr/bin/python3")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  elseif(SKBUILD)
    message(FATAL_ERROR "ecgrasp: pip install needs python3-dev and pybind11-dev "
                        "(scripts/install-deps installs them)")
  else()
    message(STATUS "ecgrasp: no Python module (needs python3-dev and pybind11-dev)")
    set(ECGRASP_PYTHON OFF)
  endif()
endif()

include(cmake/EcgraspInstall.cmake)
