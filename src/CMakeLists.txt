# One library, sources listed by stage of the data flow:
# geometry -> model -> io.
add_library(holdfast
  geometry/lip.cpp
  geometry/lip_moments.cpp
  model/wrench.cpp
  model/load_case.cpp
  model/motion.cpp
  model/motion.cpp
  model/gripper.cpp
  model/detachment.cpp
  model/friction_integrals.cpp
  model/friction_solve.cpp
  model/friction_convex.cpp
  model/evaluate.cpp
  model/vacuum_needed.cpp
  io/atomic_file.cpp
  io/input_error.cpp
  io/instance.cpp
  io/result_json.cpp
  io/report_table.cpp
  io/plot.cpp
  io/gripper_picture.cpp
  io/sweep_output.cpp
)
add_library(holdfast::holdfast ALIAS holdfast)
target_compile_features(holdfast PUBLIC cxx_std_20)
target_compile_options(holdfast PRIVATE ${HOLDFAST_WARNINGS})
target_include_directories(holdfast PUBLIC ${PROJECT_SOURCE_DIR}/include
                                    PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(holdfast PUBLIC HOLDFAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(holdfast
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::IPOPT PkgConfig::CAIRO OpenMP::OpenMP_CXX)
