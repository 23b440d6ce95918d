add_library(ecgrasp
  control/build_automaton.cc
  control/hand_geometry.cc
  control/hybrid_automaton.cc
  control/jump_condition.cc
  control/motion_check.cc
  core/camera.cc
  core/module_loader.cc
  core/contact_modes.cc
  core/obb.cc
  core/orientation_set.cc
  core/so3_grid.cc
  ece/caging.cc
  ece/ece.cc
  ece/ece_params.cc
  ece/edge_grasp.cc
  ece/environment.cc
  ece/extract_eces.cc
  ece/positioning.cc
  ece/sliding.cc
  ece/surface_grasp.cc
  ece/object_reach.cc
  ece/wall_grasp.cc
  eval/evaluate.cc
  eval/judge.cc
  eval/report_html.cc
  eval/run.cc
  scene/ground_truth.cc
  scene/render_outputs.cc
  scene/renderer.cc
  scene/scene.cc
  scene/scene_generator.cc
  io/automaton_file.cc
  io/automaton_xml.cc
  io/camera_file.cc
  io/graphviz.cc
  io/plan_file.cc
  io/png_image.cc
  io/text_file.cc
  perception/boundary_edges.cc
  perception/creases.cc
  perception/depth_image.cc
  perception/extract_features.cc
  perception/organized.cc
  perception/pcl_backend_loader.cc
  perception/pcl_cloud.cc
  perception/perception_params.cc
  draw/draw_backend_loader.cc
  pipeline/overlay.cc
  pipeline/pcd_plugin.cc
  pipeline/plan_from_depth.cc
  planning/ece_graph.cc
  planning/find_plans.cc
  planning/planner.cc
  planning/transition_rule.cc
  robot/collision_check.cc
  robot/robot_model.cc
  robot/urdf_parse.cc
  sim/arm_controller.cc
  sim/control_loop.cc
  sim/execute_plan.cc
  sim/execution_frames.cc
  sim/run_plans.cc
  sim/hand_controller.cc
  sim/physics_params.cc
  sim/robot_builder.cc
  sim/top_grasp.cc
  sim/world.cc
)
add_library(ecgrasp::ecgrasp ALIAS ecgrasp)
ecgrasp_set_warnings(ecgrasp)
set_target_properties(ecgrasp PROPERTIES
  VERSION "${PROJECT_VERSION}"
  SOVERSION "${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}"
  EXPORT_NAME ecgrasp)
target_compile_features(ecgrasp PUBLIC cxx_std_17)
target_include_directories(ecgrasp PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
# Public headers use Eigen and Boost.Graph (header-only); the rest stays private.
target_link_libraries(ecgrasp
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG ${CMAKE_DL_LIBS})
# OpenCV is a module of its own, libecgrasp_draw, loaded the first time an overlay or an
# execution frame is drawn or a TIFF/EXR depth image read (src/draw/draw_backend.h): OpenCV's
# core pulls in X11, GLX, LAPACK, gfortran and TBB, ~6 ms of binding at every start. The module
# links libecgrasp (already loaded when it is). OpenCV's imgcodecs is not linked even there: it
# pulls in ~140 shared libraries (GDAL's tree, ~0.15 s); the module loads it when a TIFF or EXR
# is read.
get_target_property(ecgrasp_imgcodecs_soname opencv_imgcodecs IMPORTED_SONAME_RELEASE)
if(NOT ecgrasp_imgcodecs_soname)
  set(ecgrasp_imgcodecs_soname "libopencv_imgcodecs.so")
endif()
add_library(ecgrasp_draw MODULE draw/draw_module.cc draw/overlay_draw.cc
                                draw/execution_frame_draw.cc)
ecgrasp_set_warnings(ecgrasp_draw)
target_include_directories(ecgrasp_draw PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(ecgrasp_draw PRIVATE ecgrasp opencv_core opencv_imgproc ${CMAKE_DL_LIBS})
target_compile_definitions(ecgrasp_draw PRIVATE
  "ECGRASP_IMGCODECS_SONAME=\"${ecgrasp_imgcodecs_soname}\"")
set_target_properties(ecgrasp_draw PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/ecgrasp")
install(TARGETS ecgrasp_draw LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/ecgrasp")
target_include_directories(ecgrasp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# PCD files are read by a module of their own, libecgrasp_pcd, loaded when the first is read
# (pipeline/pcd_plugin.cc): PCL's io library pulls in VTK, OpenNI and ~60 more shared libraries
# that no other path needs. It sits in ecgrasp/ beside libecgrasp, in the build tree and
# installed; the install prefix's path is the fallback.
find_library(ECGRASP_PCL_IO_LIBRARY NAMES pcl_io HINTS ${PCL_LIBRARY_DIRS} REQUIRED)
add_library(ecgrasp_pcd MODULE pcd/read_pcd.cc)
ecgrasp_set_warnings(ecgrasp_pcd)
target_include_directories(ecgrasp_pcd PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(ecgrasp_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ecgrasp_pcd PRIVATE Eigen3::Eigen Boost::headers ${ECGRASP_PCL_IO_LIBRARY}
                                          ${PCL_COMMON_LIBRARIES})
set_target_properties(ecgrasp_pcd PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/ecgrasp")
install(TARGETS ecgrasp_pcd LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/ecgrasp")
add_dependencies(ecgrasp ecgrasp_pcd)
set_source_files_properties(robot/robot_model.cc PROPERTIES
  COMPILE_DEFINITIONS "ECGRASP_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\"")
# The install prefix's library folder is the modules' last fallback; a wheel's prefix is a
# scratch folder of the build (it moves into site-packages), so it has none.
if(SKBUILD)
  set(ecgrasp_install_libdir "")
else()
  set(ecgrasp_install_libdir "${CMAKE_INSTALL_FULL_LIBDIR}")
endif()
set_source_files_properties(core/module_loader.cc PROPERTIES
  COMPILE_DEFINITIONS "ECGRASP_INSTALL_LIBDIR=\"${ecgrasp_install_libdir}\"")

# The PCL perception backend likewise (perception/pcl_backend.h): PCL's features,
# segmentation and search libraries, bound at start, cost every process ~0.1 s.
add_library(ecgrasp_pcl MODULE pcl_backend/pcl_backend.cc)
ecgrasp_set_warnings(ecgrasp_pcl)
target_include_directories(ecgrasp_pcl PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
                                               "${PROJECT_SOURCE_DIR}/include")
target_include_directories(ecgrasp_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ecgrasp_pcl PRIVATE Eigen3::Eigen Boost::headers ${PCL_LIBRARIES})
set_target_properties(ecgrasp_pcl PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/ecgrasp")
install(TARGETS ecgrasp_pcl LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/ecgrasp")
add_dependencies(ecgrasp ecgrasp_pcl)
# URDF parsing stays out of the public headers (robot/robot_model.h).
target_link_libraries(ecgrasp PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)
# FCL and OctoMap are a module too (robot/occupancy_backend.h), behind robot::OccupancyMap's
# pimpl: FCL's ~29 000 symbol relocations were most of the loader's work at every start.
add_library(ecgrasp_fcl MODULE fcl_backend/fcl_backend.cc)
ecgrasp_set_warnings(ecgrasp_fcl)
target_include_directories(ecgrasp_fcl PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
                                               "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(ecgrasp_fcl PRIVATE Eigen3::Eigen fcl)
set_target_properties(ecgrasp_fcl PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/ecgrasp")
install(TARGETS ecgrasp_fcl LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/ecgrasp")
add_dependencies(ecgrasp ecgrasp_fcl)
# Bullet (double precision build, Debian's bullet-float64) stays behind sim::World's pimpl.
target_link_libraries(ecgrasp PRIVATE PkgConfig::BulletFloat64)
# Private headers of the library (src/<module>/*.h) are included as "<module>/<name>.h".
target_include_directories(ecgrasp PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
