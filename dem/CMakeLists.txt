# Discrete elements: particles, contacts, bonds, walls, integrator. No file I/O.
flexmem_layer_library(flexmem_dem flexmem_meshes flexmem_linalg Eigen3::Eigen OpenMP::OpenMP_CXX)
# No FMA contraction: the AVX2 and default clones of the contact kernel must round alike;
# no errno/trapping semantics so sqrt and selects vectorize (rounding is unchanged).
target_compile_options(flexmem_dem PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
