# Discrete elements: particles, contacts, bonds, walls, integrator. No file I/O.
flexmem_layer_library(flexmem_dem flexmem_meshes Eigen3::Eigen OpenMP::OpenMP_CXX)
