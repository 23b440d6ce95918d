# Installs headers, the library, the apps and a relocatable ecgraspConfig.cmake, so that a
# consumer writes find_package(ecgrasp REQUIRED) + target_link_libraries(x ecgrasp::ecgrasp).
include(CMakePackageConfigHelpers)

set(ECGRASP_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ecgrasp")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/ecgrasp" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS ecgrasp EXPORT ecgraspTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(EXPORT ecgraspTargets NAMESPACE ecgrasp:: DESTINATION "${ECGRASP_CMAKE_DIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/" DESTINATION "${CMAKE_INSTALL_DATADIR}/ecgrasp")

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/ecgraspConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/ecgraspConfig.cmake" INSTALL_DESTINATION "${ECGRASP_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ecgraspConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ecgraspConfig.cmake"
              "${PROJECT_BINARY_DIR}/ecgraspConfigVersion.cmake"
        DESTINATION "${ECGRASP_CMAKE_DIR}")
