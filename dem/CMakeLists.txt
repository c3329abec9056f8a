# Discrete elements: particles, contacts, bonds, walls, integrator. No file I/O.
file(GLOB FLEXMEM_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexmem_dem ${FLEXMEM_DEM_SOURCES})
target_include_directories(flexmem_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexmem_dem PUBLIC flexmem_meshes Eigen3::Eigen OpenMP::OpenMP_CXX)
