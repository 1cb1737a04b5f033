# Another project using the installed holdfast package (tests/CMakeLists.txt installs this build
# into a temporary prefix, configures this folder against it, builds and runs the program).
cmake_minimum_required(VERSION 3.22)
project(holdfast_downstream LANGUAGES CXX)
find_package(holdfast 0.1 CONFIG REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE holdfast::holdfast)
