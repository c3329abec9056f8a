# Static load cases of the membrane models against closed forms, the radius-ratio study.
flexmem_layer_library(flexmem_verification flexmem_coupling flexmem_io)
