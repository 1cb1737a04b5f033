find_package(GTest REQUIRED)
include(GoogleTest)

# holdfast_add_test(NAME): one <unit>_test.cpp per unit, linked with the library and GTest.
function(holdfast_add_test name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${HOLDFAST_WARNINGS})
  target_link_libraries(${name} PRIVATE holdfast::holdfast GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE
    HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HOLDFAST_BINARY="$<TARGET_FILE:holdfast_cli>")
  # Tests that run the real command need it built first.
  add_dependencies(${name} holdfast_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

holdfast_add_test(lip_test)
holdfast_add_test(normal_test)
holdfast_add_test(friction_integrals_test)
holdfast_add_test(friction_solve_test)
holdfast_add_test(plot_test)
holdfast_add_test(friction_convex_test)
holdfast_add_test(instance_test)
holdfast_add_test(motion_test)
holdfast_add_test(cli_test nlohmann_json::nlohmann_json)
holdfast_add_test(gripper_test)
holdfast_add_test(gripper_picture_test)
holdfast_add_test(catalog_test nlohmann_json::nlohmann_json)
holdfast_add_test(sizing_rule_test)
holdfast_add_test(placement_region_test)
holdfast_add_test(layout_problem_test)
holdfast_add_test(layout_optimizer_test)
holdfast_add_test(face_test)
holdfast_add_test(dxf_face_test nlohmann_json::nlohmann_json)
