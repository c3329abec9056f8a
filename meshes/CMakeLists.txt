# Surface mesh type, cylinder generators, gmsh .msh I/O, measured cylinder geometry.
flexmem_layer_library(flexmem_meshes flexmem_core Eigen3::Eigen)
target_link_libraries(flexmem_meshes PRIVATE flexmem_gmsh)

# The .geo source is embedded so the binary needs no data files at run time.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/cylinder.geo FLEXMEM_CYLINDER_GEO)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cylinder.geo)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cylinder_geo.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/cylinder_geo.cpp @ONLY)
target_sources(flexmem_meshes PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/cylinder_geo.cpp)
