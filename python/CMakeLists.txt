# The Python package `ecgrasp` (pybind11): ecgrasp/__init__.py re-exports the extension
# ecgrasp._ecgrasp. In the build tree the package is python/ecgrasp (PYTHONPATH=<build>/python).
pybind11_add_module(ecgrasp_python NO_EXTRAS ecgrasp_module.cc)
set(ECGRASP_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/ecgrasp")
# Installed with cmake: <libdir>/python3/dist-packages/ecgrasp, libecgrasp three folders up. In
# the wheel (pip install ., scikit-build-core): the package is the install prefix, libecgrasp in
# its lib/.
set_target_properties(ecgrasp_python PROPERTIES
  OUTPUT_NAME _ecgrasp
  LIBRARY_OUTPUT_DIRECTORY "${ECGRASP_PYTHON_PACKAGE_DIR}"
  INSTALL_RPATH "$ORIGIN/../../..;$ORIGIN/lib")
target_link_libraries(ecgrasp_python PRIVATE ecgrasp::ecgrasp)
add_dependencies(ecgrasp_python ecgrasp_draw)
set(ecgrasp_python_files ecgrasp/__init__.py ecgrasp/_ecgrasp.pyi ecgrasp/py.typed)
foreach(file IN LISTS ecgrasp_python_files)
  configure_file("${file}" "${CMAKE_CURRENT_BINARY_DIR}/${file}" COPYONLY)
endforeach()
if(SKBUILD)
  set(ECGRASP_PYTHON_INSTALL_PACKAGE_DIR "." CACHE STRING "where the Python package is installed")
else()
  # Beside libecgrasp: <prefix>/lib/<arch>/python3/dist-packages, Debian's place for modules.
  set(ECGRASP_PYTHON_INSTALL_PACKAGE_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ecgrasp"
      CACHE STRING "where the Python package is installed")
endif()
install(TARGETS ecgrasp_python LIBRARY DESTINATION "${ECGRASP_PYTHON_INSTALL_PACKAGE_DIR}")
install(FILES ${ecgrasp_python_files} DESTINATION "${ECGRASP_PYTHON_INSTALL_PACKAGE_DIR}")
if(ECGRASP_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ECGRASP_APPS_DIR=$<TARGET_FILE_DIR:ecgrasp-plan>;ECGRASP_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  # The README's example (python/examples): exits 0, its best plan succeeds, and it draws its
  # picture when matplotlib is installed.
  add_test(NAME python_example
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/examples/plan_and_draw.py"
                   "${CMAKE_CURRENT_BINARY_DIR}/example_plans.png")
  set_tests_properties(python_example PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "plan 0 in simulation: (failure|unreachable|collision)")
  # pip install . into a fresh venv: builds the project once more (ccache serves most of it).
  add_test(NAME python_wheel
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/tests/check_wheel.sh" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(python_wheel PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 2400 LABELS wheel)
endif()
