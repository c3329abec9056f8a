# The triaxial experiment: case file, stages, lateral boundaries, measurements, output, compare.
flexmem_layer_library(flexmem_triaxial flexmem_coupling flexmem_io tomlplusplus::tomlplusplus)
file(GLOB boundary_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/*.cpp)
target_sources(flexmem_triaxial PRIVATE ${boundary_sources})
target_link_libraries(flexmem_triaxial PRIVATE flexmem_voro)  # Voronoi cells (voronoi_volume.cpp)
