# Every dependency comes from a Debian 12 package; a missing one names its package.

macro(flexmem_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "flexmem: ${what} not found. Install it with: apt-get install -y ${package}")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
flexmem_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)

find_package(OpenMP QUIET COMPONENTS CXX)
flexmem_require(OpenMP_CXX_FOUND "OpenMP (C++)" "libgomp1 (comes with g++)")

find_package(HDF5 QUIET COMPONENTS C CXX)
flexmem_require(HDF5_FOUND "HDF5 (C and C++ APIs)" libhdf5-dev)

find_package(tomlplusplus 3 QUIET)
flexmem_require(tomlplusplus_FOUND "toml++ 3" libtomlplusplus-dev)

find_package(CLI11 2 QUIET)
flexmem_require(CLI11_FOUND "CLI11 2" libcli11-dev)

# CHOLMOD has no CMake config in Debian 12: find header and libraries by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATHS /usr/include/suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSE_CONFIG_LIBRARY)
  set(CHOLMOD_FOUND TRUE)
endif()
flexmem_require(CHOLMOD_FOUND "SuiteSparse CHOLMOD" libsuitesparse-dev)
add_library(flexmem_cholmod INTERFACE)
target_include_directories(flexmem_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(flexmem_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})

# voro++ (Voronoi cells) ships no CMake config either.
find_path(VORO_INCLUDE_DIR voro++/voro++.hh)
find_library(VORO_LIBRARY voro++)
if(VORO_INCLUDE_DIR AND VORO_LIBRARY)
  set(VORO_FOUND TRUE)
endif()
flexmem_require(VORO_FOUND "voro++" voro++-dev)
add_library(flexmem_voro INTERFACE)
target_include_directories(flexmem_voro SYSTEM INTERFACE ${VORO_INCLUDE_DIR})
target_link_libraries(flexmem_voro INTERFACE ${VORO_LIBRARY})

# gmsh 4.8 ships no CMake config either.
find_path(GMSH_INCLUDE_DIR gmsh.h)
find_library(GMSH_LIBRARY gmsh)
if(GMSH_INCLUDE_DIR AND GMSH_LIBRARY)
  set(GMSH_FOUND TRUE)
endif()
flexmem_require(GMSH_FOUND "gmsh C++ API" libgmsh-dev)
add_library(flexmem_gmsh INTERFACE)
target_include_directories(flexmem_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(flexmem_gmsh INTERFACE ${GMSH_LIBRARY})

if(FLEXMEM_TESTS)
  find_path(CATCH2_INCLUDE_DIR catch2/catch.hpp)
  if(CATCH2_INCLUDE_DIR)
    set(CATCH2_FOUND TRUE)
  endif()
  flexmem_require(CATCH2_FOUND "Catch2 v2 (catch2/catch.hpp)" catch2)
endif()

if(FLEXMEM_PYTHON)
  # Debian's interpreter (its numpy, h5py, pytest), not whatever python3 comes first on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the flexmem module and its tests")
  endif()
  find_package(Python3 3.11 QUIET COMPONENTS Interpreter Development.Module)
  flexmem_require(Python3_FOUND "Python 3.11 headers (Python3_EXECUTABLE=${Python3_EXECUTABLE})" python3-dev)
  find_package(pybind11 2.10 QUIET CONFIG)
  flexmem_require(pybind11_FOUND "pybind11 2.10" "pybind11-dev python3-pybind11")
  # Relative to the install prefix; Debian's python3 reads <prefix>/lib/python3.X/dist-packages for /usr/local.
  set(FLEXMEM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE STRING "Where cmake --install puts the flexmem Python module (relative to CMAKE_INSTALL_PREFIX)")
endif()

# One library per layer folder, built from every .cpp in it (INTERFACE while it has none).
function(flexmem_layer_library name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(sources)
    add_library(${name} ${sources})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()
