cmake_minimum_required(VERSION 3.25)
project(flexmem VERSION 0.1.0 LANGUAGES C CXX)  # C: CMake's FindHDF5 needs it

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLEXMEM_WERROR "Treat warnings as errors (CI)" OFF)
option(FLEXMEM_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(FLEXMEM_TESTS "Build the Catch2 test suite" ON)
option(FLEXMEM_PYTHON "Build the Python module flexmem (pybind11, python/)" ON)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
if(FLEXMEM_PYTHON)
  # The Python module links the layer libraries into a shared object. Without interposition the
  # code is optimised as the executables' default position-independent code is.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)  # GCC 12 false positive on std::string operator+ (GCC bug 105651)
endif()
if(FLEXMEM_WERROR)
  add_compile_options(-Werror)
endif()
if(FLEXMEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(-Wno-maybe-uninitialized)  # GCC 12 false positives in libstdc++ under instrumentation
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per folder; dependencies point one way (docs/architecture.md):
#   {apps, python} -> report, apps -> bench; report -> {triaxial, verification} -> {coupling, io} -> {dem, fem} -> {meshes, linalg} -> core
add_subdirectory(core)
add_subdirectory(meshes)
add_subdirectory(linalg)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(io)
add_subdirectory(triaxial)
add_subdirectory(verification)
add_subdirectory(report)
add_subdirectory(bench)
add_subdirectory(apps)
if(FLEXMEM_PYTHON)
  add_subdirectory(python)
endif()
if(FLEXMEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
