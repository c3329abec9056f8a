# The Python module `flexmem` (pybind11) on top of the library, like apps/: cases and their keys,
# triaxial/compare/verification runs, run folders read back as numpy arrays. It is a package,
# build/python/flexmem/: __init__.py (sets the OpenMP wait policy before libgomp loads, then
# imports everything) and the extension _flexmem (PYTHONPATH=build/python /usr/bin/python3 -c
# 'import flexmem'); cmake --install puts both into FLEXMEM_PYTHON_INSTALL_DIR/flexmem.
file(GLOB FLEXMEM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(flexmem_python MODULE NO_EXTRAS ${FLEXMEM_PYTHON_SOURCES})
set(FLEXMEM_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/flexmem)
set_target_properties(flexmem_python PROPERTIES OUTPUT_NAME _flexmem LIBRARY_OUTPUT_DIRECTORY ${FLEXMEM_PYTHON_PACKAGE_DIR})
target_link_libraries(flexmem_python PRIVATE flexmem_report flexmem_triaxial flexmem_verification)
target_compile_definitions(flexmem_python PRIVATE FLEXMEM_VERSION="${PROJECT_VERSION}"
                           FLEXMEM_BUILD_EXECUTABLE="$<TARGET_FILE:flexmem>"
                           FLEXMEM_INSTALLED_EXECUTABLE="${CMAKE_INSTALL_FULL_BINDIR}/flexmem")
# The package's pure-Python part, copied at configure time (and again whenever it changes).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/flexmem/__init__.py ${FLEXMEM_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)
install(TARGETS flexmem_python LIBRARY DESTINATION ${FLEXMEM_PYTHON_INSTALL_DIR}/flexmem)
install(FILES ${FLEXMEM_PYTHON_PACKAGE_DIR}/__init__.py DESTINATION ${FLEXMEM_PYTHON_INSTALL_DIR}/flexmem)
