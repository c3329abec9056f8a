# The peer benchmark workloads (W1, W2) behind `flexmem bench`; the scripts beside them time runs.
flexmem_layer_library(flexmem_bench flexmem_dem flexmem_io)
