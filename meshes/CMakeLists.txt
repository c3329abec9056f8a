# Base layer: surface mesh type, cylinder generators, gmsh .msh I/O.
file(GLOB FLEXMEM_MESHES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexmem_meshes ${FLEXMEM_MESHES_SOURCES})
target_include_directories(flexmem_meshes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexmem_meshes PUBLIC Eigen3::Eigen PRIVATE flexmem_gmsh)
target_compile_definitions(flexmem_meshes PRIVATE FLEXMEM_MESHES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
