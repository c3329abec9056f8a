# Finite elements: CST membrane, DKT bending, sparse assembly, CHOLMOD solve. No file I/O.
file(GLOB FLEXMEM_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexmem_fem ${FLEXMEM_FEM_SOURCES})
target_include_directories(flexmem_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexmem_fem PUBLIC flexmem_meshes Eigen3::Eigen flexmem_cholmod OpenMP::OpenMP_CXX)
