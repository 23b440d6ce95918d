add_library(ecgrasp_cli STATIC cli.cc)
ecgrasp_set_warnings(ecgrasp_cli)
target_include_directories(ecgrasp_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(ecgrasp_cli PUBLIC ecgrasp::ecgrasp)

add_executable(ecgrasp-graph ecgrasp-graph.cc)
ecgrasp_set_warnings(ecgrasp-graph)
target_link_libraries(ecgrasp-graph PRIVATE ecgrasp_cli)

set_target_properties(ecgrasp-graph PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ecgrasp-graph RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
