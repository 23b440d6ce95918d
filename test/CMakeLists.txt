find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest program per header under test; tests find data through ECGRASP_DATA_DIR (and
# the README through ECGRASP_SOURCE_DIR).
function(ecgrasp_add_test name source)
  add_executable(${name} ${source})
  ecgrasp_set_warnings(${name})
  target_link_libraries(${name} PRIVATE ecgrasp::ecgrasp GTest::gtest GTest::gtest_main ${ARGN})
  add_dependencies(${name} ecgrasp_draw)
  # Shared test helpers are included as "<module>/<name>.h".
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE
    ECGRASP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    ECGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ECGRASP_APPS_DIR="$<TARGET_FILE_DIR:ecgrasp-graph>")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

ecgrasp_add_test(obb_test core/obb_test.cc)
ecgrasp_add_test(so3_grid_test core/so3_grid_test.cc)
ecgrasp_add_test(orientation_set_test core/orientation_set_test.cc)
ecgrasp_add_test(contact_modes_test core/contact_modes_test.cc)
ecgrasp_add_test(wrench_test core/wrench_test.cc)
ecgrasp_add_test(camera_test core/camera_test.cc)
ecgrasp_add_test(ece_test ece/ece_test.cc)
ecgrasp_add_test(extractors_test ece/extractors_test.cc)
ecgrasp_add_test(transition_rule_test planning/transition_rule_test.cc)
ecgrasp_add_test(ece_graph_test planning/ece_graph_test.cc)
ecgrasp_add_test(find_plans_test planning/find_plans_test.cc)
ecgrasp_add_test(plan_file_test io/plan_file_test.cc)
ecgrasp_add_test(png_image_test io/png_image_test.cc ${OpenCV_LIBS} PNG::PNG)
ecgrasp_add_test(text_input_test io/text_input_test.cc)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)  # read_graphviz, to parse our DOT back
ecgrasp_add_test(graphviz_test io/graphviz_test.cc Boost::graph)
ecgrasp_add_test(scene_test scene/scene_test.cc)
ecgrasp_add_test(renderer_test scene/renderer_test.cc)
ecgrasp_add_test(ground_truth_test scene/ground_truth_test.cc)
ecgrasp_add_test(scene_generator_test scene/scene_generator_test.cc)
# PCL: the organized backend's pixel edges are checked against pcl::OrganizedEdgeBase.
ecgrasp_add_test(extract_features_test perception/extract_features_test.cc ${PCL_LIBRARIES})
target_include_directories(extract_features_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
ecgrasp_add_test(pcl_cloud_test perception/pcl_cloud_test.cc ${PCL_LIBRARIES})
target_include_directories(pcl_cloud_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
ecgrasp_add_test(plan_from_depth_test pipeline/plan_from_depth_test.cc)
ecgrasp_add_test(overlay_test pipeline/overlay_test.cc)
# PCD files written by PCL's own writer, in its three encodings.
ecgrasp_add_test(pcd_input_test pipeline/pcd_input_test.cc ${ECGRASP_PCL_IO_LIBRARY}
                 ${PCL_LIBRARIES})
target_include_directories(pcd_input_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
ecgrasp_add_test(judge_test eval/judge_test.cc)
ecgrasp_add_test(run_test eval/run_test.cc)
ecgrasp_add_test(evaluate_test eval/evaluate_test.cc nlohmann_json::nlohmann_json)
ecgrasp_add_test(real_scenes_test pipeline/real_scenes_test.cc nlohmann_json::nlohmann_json)
ecgrasp_add_test(ecgrasp_graph_app_test apps/ecgrasp_graph_app_test.cc)
add_dependencies(ecgrasp_graph_app_test ecgrasp-graph)
ecgrasp_add_test(ecgrasp_render_app_test apps/ecgrasp_render_app_test.cc)
add_dependencies(ecgrasp_render_app_test ecgrasp-render)
ecgrasp_add_test(ecgrasp_gen_scenes_app_test apps/ecgrasp_gen_scenes_app_test.cc)
add_dependencies(ecgrasp_gen_scenes_app_test ecgrasp-gen-scenes)
ecgrasp_add_test(ecgrasp_plan_app_test apps/ecgrasp_plan_app_test.cc ${OpenCV_LIBS})
add_dependencies(ecgrasp_plan_app_test ecgrasp-plan)
ecgrasp_add_test(ecgrasp_eval_app_test apps/ecgrasp_eval_app_test.cc nlohmann_json::nlohmann_json)
add_dependencies(ecgrasp_eval_app_test ecgrasp-eval)

# A consumer project built against the *installed* package (OMPL's habit).
add_test(NAME cmake_export_consumer
  COMMAND "${CMAKE_COMMAND}"
    -DECGRASP_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/cmake_export
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_export
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_FLAGS=${CMAKE_CXX_FLAGS}
    -DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run_consumer.cmake")
set_tests_properties(cmake_export_consumer PROPERTIES TIMEOUT 300)

# The tree is formatted (clang-format, .clang-format at the top).
find_program(ECGRASP_CLANG_FORMAT clang-format)
if(ECGRASP_CLANG_FORMAT)
  add_test(NAME clang_format
    COMMAND "${CMAKE_COMMAND}" -DCLANG_FORMAT=${ECGRASP_CLANG_FORMAT}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P "${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake")
endif()

ecgrasp_add_test(robot_model_test robot/robot_model_test.cc)
# The robot descriptions pass urdfdom's own checker (liburdfdom-tools), when it is installed.
find_program(ECGRASP_CHECK_URDF check_urdf)
if(ECGRASP_CHECK_URDF)
  foreach(urdf wam7 bh262 wam7_bh262)
    add_test(NAME check_urdf_${urdf}
      COMMAND "${ECGRASP_CHECK_URDF}" "${PROJECT_SOURCE_DIR}/data/urdf/${urdf}.urdf")
  endforeach()
endif()

ecgrasp_add_test(world_test sim/world_test.cc)
ecgrasp_add_test(physics_test sim/physics_test.cc)
ecgrasp_add_test(hand_controller_test sim/hand_controller_test.cc)
target_include_directories(physics_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
ecgrasp_add_test(ecgrasp_sim_app_test apps/ecgrasp_sim_app_test.cc nlohmann_json::nlohmann_json)
add_dependencies(ecgrasp_sim_app_test ecgrasp-render ecgrasp-plan)
add_dependencies(ecgrasp_sim_app_test ecgrasp-sim)

ecgrasp_add_test(hybrid_automaton_test control/hybrid_automaton_test.cc)
ecgrasp_add_test(jump_condition_test control/jump_condition_test.cc)
ecgrasp_add_test(hand_geometry_test control/hand_geometry_test.cc)
ecgrasp_add_test(build_automaton_test control/build_automaton_test.cc)
ecgrasp_add_test(automaton_file_test io/automaton_file_test.cc)
ecgrasp_add_test(execute_plan_test sim/execute_plan_test.cc nlohmann_json::nlohmann_json)
ecgrasp_add_test(execution_frames_test sim/execution_frames_test.cc)
ecgrasp_add_test(motion_check_test control/motion_check_test.cc)
ecgrasp_add_test(collision_check_test robot/collision_check_test.cc)
ecgrasp_add_test(automaton_xml_test io/automaton_xml_test.cc tinyxml2::tinyxml2)
