# DEM-FEM coupling: sphere-triangle contact, membrane contact lists, the coupled time step.
flexmem_layer_library(flexmem_coupling flexmem_dem flexmem_fem)
# As in dem/: no FMA contraction (the AVX2 and default clones of the contact batch round alike),
# no errno/trapping semantics so that sqrt and selects vectorize (rounding is unchanged).
target_compile_options(flexmem_coupling PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
