# One library, sources listed by stage of the data flow:
# geometry -> model -> io.
add_library(holdfast
  geometry/lip.cpp
  geometry/lip_moments.cpp
  geometry/face.cpp
  geometry/face_cgal.cpp
  geometry/placement_region.cpp
  geometry/region_query.cpp
  model/wrench.cpp
  model/load_case.cpp
  model/motion.cpp
  model/gripper.cpp
  model/detachment.cpp
  model/friction_integrals.cpp
  model/friction_solve.cpp
  model/friction_convex.cpp
  model/evaluate.cpp
  model/vacuum_needed.cpp
  model/sizing_rule.cpp
  optimize/layout_problem.cpp
  optimize/ipopt_layout.cpp
  optimize/nlopt_layout.cpp
  optimize/layout_optimizer.cpp
  optimize/packing.cpp
  optimize/layout_run.cpp
  optimize/layout_design.cpp
  io/atomic_file.cpp
  io/input_error.cpp
  io/input_file.cpp
  io/instance.cpp
  io/dxf_face.cpp
  io/layout_dxf.cpp
  io/catalog.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_catalog.cpp
  io/result_json.cpp
  io/report_table.cpp
  io/plot.cpp
  io/gripper_picture.cpp
  io/sweep_output.cpp
  io/layout_output.cpp
  io/part_run.cpp
  io/batch.cpp
  io/verdict.cpp
)
add_library(holdfast::holdfast ALIAS holdfast)

# The cup catalogue, compiled in so that the binary needs no data file at run time.
set(HOLDFAST_CATALOG_FILE ${PROJECT_SOURCE_DIR}/instances/catalog/cups.json)
file(READ ${HOLDFAST_CATALOG_FILE} HOLDFAST_CATALOG_JSON)
configure_file(io/builtin_catalog.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_catalog.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOLDFAST_CATALOG_FILE})
target_compile_features(holdfast PUBLIC cxx_std_20)
target_compile_options(holdfast PRIVATE ${HOLDFAST_WARNINGS})
target_include_directories(holdfast PUBLIC ${PROJECT_SOURCE_DIR}/include
                                    PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(holdfast PUBLIC HOLDFAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(holdfast
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::IPOPT PkgConfig::NLOPT PkgConfig::CAIRO OpenMP::OpenMP_CXX)
target_link_libraries(holdfast PRIVATE CGAL::CGAL)
# dxflib (Debian libdxflib-dev) ships no CMake config: one header directory and one library.
find_path(DXFLIB_INCLUDE_DIR dxflib/dl_dxf.h REQUIRED)
find_library(DXFLIB_LIBRARY dxflib REQUIRED)
target_include_directories(holdfast SYSTEM PRIVATE ${DXFLIB_INCLUDE_DIR})
target_link_libraries(holdfast PRIVATE ${DXFLIB_LIBRARY})
