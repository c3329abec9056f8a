# `flexmem report`: runs (or reuses) the paper's verification and triaxial studies and writes one
# self-contained index.html.
flexmem_layer_library(flexmem_report flexmem_triaxial flexmem_verification)
target_compile_definitions(flexmem_report PRIVATE FLEXMEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
