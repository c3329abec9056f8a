# Experiments, case files, output (HDF5/XDMF/CSV), DEM-FEM contact.
file(GLOB FLEXMEM_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexmem_coupling ${FLEXMEM_COUPLING_SOURCES})
target_include_directories(flexmem_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(flexmem_coupling SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(flexmem_coupling PUBLIC flexmem_dem flexmem_fem ${HDF5_LIBRARIES} tomlplusplus::tomlplusplus)
