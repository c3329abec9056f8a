# The `flexmem` command line: thin, parses and dispatches to library code.
file(GLOB FLEXMEM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flexmem ${FLEXMEM_APP_SOURCES})
target_link_libraries(flexmem PRIVATE flexmem_report flexmem_bench CLI11::CLI11)
target_compile_definitions(flexmem PRIVATE FLEXMEM_VERSION="${PROJECT_VERSION}")

# `flexmem-bench`: the bench workloads alone; --as-needed drops the shared libraries (gmsh,
# HDF5, CHOLMOD) that the DEM objects it links never call, so they are not loaded at start-up.
add_executable(flexmem-bench flexmem_bench/main.cpp command_bench.cpp wait_policy.cpp)
target_link_libraries(flexmem-bench PRIVATE flexmem_bench CLI11::CLI11)
target_link_options(flexmem-bench PRIVATE -Wl,--as-needed)
target_compile_definitions(flexmem-bench PRIVATE FLEXMEM_VERSION="${PROJECT_VERSION}")
install(TARGETS flexmem flexmem-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
