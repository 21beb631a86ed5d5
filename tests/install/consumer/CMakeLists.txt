# A program using the installed ascentopt package, built by the ctest
# install.consumer (tests/install/install_package.cmake) with
# -DCMAKE_PREFIX_PATH=<the install prefix>. It sets no C++ standard: the
# package's targets ask for C++20 themselves.
cmake_minimum_required(VERSION 3.20)
project(ascentopt_consumer LANGUAGES CXX)
find_package(ascentopt 0.1 CONFIG REQUIRED)
add_executable(ascentopt_consumer main.cpp)
target_link_libraries(ascentopt_consumer PRIVATE ascentopt::core ascentopt::problems)
