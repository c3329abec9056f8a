# The `flexmem` command line: thin, parses and dispatches to library code.
file(GLOB FLEXMEM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flexmem ${FLEXMEM_APP_SOURCES})
target_link_libraries(flexmem PRIVATE flexmem_report flexmem_bench CLI11::CLI11)
target_compile_definitions(flexmem PRIVATE FLEXMEM_VERSION="${PROJECT_VERSION}")
install(TARGETS flexmem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
