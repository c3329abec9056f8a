# Files: atomic writes, HDF5, XDMF, DEM state files, particle data files, plot-script runner.
flexmem_layer_library(flexmem_io flexmem_dem ${HDF5_LIBRARIES})
target_include_directories(flexmem_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
