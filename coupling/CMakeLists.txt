# Experiments, case files, output (HDF5/XDMF/CSV), DEM-FEM contact.
flexmem_layer_library(flexmem_coupling flexmem_dem flexmem_fem ${HDF5_LIBRARIES} tomlplusplus::tomlplusplus)
target_include_directories(flexmem_coupling SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
