# Catch2 v2: one executable per layer, one CTest entry per test case.
add_library(flexmem_catch_main OBJECT catch_main.cpp)
target_include_directories(flexmem_catch_main SYSTEM PUBLIC ${CATCH2_INCLUDE_DIR})

find_package(Catch2 2 QUIET)
if(Catch2_FOUND)
  include(Catch)
  set(CATCH_CMAKE TRUE)
endif()

function(flexmem_test_folder folder library)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${folder} ${sources} $<TARGET_OBJECTS:flexmem_catch_main>)
  target_include_directories(test_${folder} SYSTEM PRIVATE ${CATCH2_INCLUDE_DIR})
  target_link_libraries(test_${folder} PRIVATE ${library})
  target_compile_definitions(test_${folder} PRIVATE
    FLEXMEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXMEM_BINARY="$<TARGET_FILE:flexmem>")
  if(folder STREQUAL "report")
    add_dependencies(test_${folder} flexmem)  # the triaxial chapter runs its seeds with the real binary
  endif()
  if(folder STREQUAL "apps")
    add_dependencies(test_${folder} flexmem flexmem-bench)  # the CLI tests run the real binaries
    target_compile_definitions(test_${folder} PRIVATE FLEXMEM_BENCH_BINARY="$<TARGET_FILE:flexmem-bench>")
    if(FLEXMEM_SANITIZE)
      target_compile_definitions(test_${folder} PRIVATE FLEXMEM_SANITIZED_BUILD=1)  # skips the minutes-long report run
    endif()
  endif()
  if(CATCH_CMAKE)
    catch_discover_tests(test_${folder} TEST_PREFIX "${folder}: ")
  else()
    add_test(NAME ${folder} COMMAND test_${folder})
  endif()
endfunction()

flexmem_test_folder(core flexmem_core)
flexmem_test_folder(meshes flexmem_meshes)
flexmem_test_folder(linalg flexmem_linalg)
flexmem_test_folder(dem flexmem_dem)
flexmem_test_folder(fem flexmem_fem)
flexmem_test_folder(coupling flexmem_coupling)
flexmem_test_folder(io flexmem_io)
flexmem_test_folder(triaxial flexmem_triaxial)
flexmem_test_folder(verification flexmem_verification)
flexmem_test_folder(report flexmem_report)
flexmem_test_folder(apps flexmem_triaxial)

# The Python module: each pytest file of tests/python and each example script is one CTest entry,
# run with the interpreter the module was built for.
if(FLEXMEM_PYTHON)
  if(FLEXMEM_SANITIZE)
    message(STATUS "flexmem: the Python tests are not registered in a sanitizer build (an uninstrumented "
                   "python3 cannot host the ASan runtime without LD_PRELOAD); the module is still built")
  else()
    set(python_env "PYTHONPATH=$<TARGET_FILE_DIR:flexmem_python>/.." "FLEXMEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
    file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    foreach(file ${python_tests})
      get_filename_component(name ${file} NAME)
      add_test(NAME "python: ${name}"
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                       --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-${name} ${file})
      set_tests_properties("python: ${name}" PROPERTIES ENVIRONMENT "${python_env}")
    endforeach()
    file(GLOB examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.py)
    foreach(file ${examples})
      get_filename_component(name ${file} NAME)
      add_test(NAME "examples: ${name}" COMMAND ${Python3_EXECUTABLE} ${file} ${CMAKE_CURRENT_BINARY_DIR}/examples/${name}.out)
      set_tests_properties("examples: ${name}" PROPERTIES ENVIRONMENT "${python_env}")
    endforeach()
  endif()
endif()
