add_executable(holdfast_cli holdfast.cpp)
set_target_properties(holdfast_cli PROPERTIES OUTPUT_NAME holdfast
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_options(holdfast_cli PRIVATE ${HOLDFAST_WARNINGS})
target_link_libraries(holdfast_cli PRIVATE holdfast::holdfast CLI11::CLI11)
