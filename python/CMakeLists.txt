# The Python module `flexmem` (pybind11) on top of the library, like apps/: cases and their keys,
# triaxial/compare/verification runs, run folders read back as numpy arrays. It lands in
# build/python (PYTHONPATH=build/python /usr/bin/python3 -c 'import flexmem') and is installed by
# cmake --install into FLEXMEM_PYTHON_INSTALL_DIR.
file(GLOB FLEXMEM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(flexmem_python MODULE NO_EXTRAS ${FLEXMEM_PYTHON_SOURCES})
set_target_properties(flexmem_python PROPERTIES OUTPUT_NAME flexmem LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(flexmem_python PRIVATE flexmem_triaxial flexmem_verification)
target_compile_definitions(flexmem_python PRIVATE FLEXMEM_VERSION="${PROJECT_VERSION}"
                           FLEXMEM_BUILD_EXECUTABLE="$<TARGET_FILE:flexmem>"
                           FLEXMEM_INSTALLED_EXECUTABLE="${CMAKE_INSTALL_FULL_BINDIR}/flexmem")
install(TARGETS flexmem_python LIBRARY DESTINATION ${FLEXMEM_PYTHON_INSTALL_DIR})
