# The Python module `ecgrasp` (pybind11): import ecgrasp; ecgrasp.plan(depth_array, camera, object).
pybind11_add_module(ecgrasp_python NO_EXTRAS ecgrasp_module.cc)
set_target_properties(ecgrasp_python PROPERTIES
  OUTPUT_NAME ecgrasp
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  INSTALL_RPATH "$ORIGIN/../..")
target_link_libraries(ecgrasp_python PRIVATE ecgrasp::ecgrasp)
add_dependencies(ecgrasp_python ecgrasp_draw)
configure_file(ecgrasp.pyi "${CMAKE_CURRENT_BINARY_DIR}/ecgrasp.pyi" COPYONLY)
# Beside libecgrasp: <prefix>/lib/<arch>/python3/dist-packages, Debian's place for modules.
set(ECGRASP_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "where the Python module is installed")
install(TARGETS ecgrasp_python LIBRARY DESTINATION "${ECGRASP_PYTHON_INSTALL_DIR}")
install(FILES ecgrasp.pyi DESTINATION "${ECGRASP_PYTHON_INSTALL_DIR}")
if(ECGRASP_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ECGRASP_APPS_DIR=$<TARGET_FILE_DIR:ecgrasp-plan>;ECGRASP_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
