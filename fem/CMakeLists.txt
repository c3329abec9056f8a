# Finite elements: CST membrane, DKT bending (static and co-rotated), SVK explicit membrane, assembly. No file I/O.
flexmem_layer_library(flexmem_fem flexmem_meshes flexmem_linalg Eigen3::Eigen OpenMP::OpenMP_CXX)
