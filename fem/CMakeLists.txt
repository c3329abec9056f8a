# Finite elements: CST membrane, DKT bending, sparse assembly, CHOLMOD solve. No file I/O.
flexmem_layer_library(flexmem_fem flexmem_meshes Eigen3::Eigen flexmem_cholmod OpenMP::OpenMP_CXX)
