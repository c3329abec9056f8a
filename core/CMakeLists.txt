# Base layer: the error type and input checks every other layer uses. No dependencies.
flexmem_layer_library(flexmem_core)
