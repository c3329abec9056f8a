# DEM-FEM coupling: sphere-triangle contact, membrane contact lists, the coupled time step.
flexmem_layer_library(flexmem_coupling flexmem_dem flexmem_fem)
