# Sparse linear algebra shared by dem and fem: block-sparse assembly, Dirichlet elimination, CHOLMOD.
flexmem_layer_library(flexmem_linalg flexmem_core Eigen3::Eigen flexmem_cholmod)
