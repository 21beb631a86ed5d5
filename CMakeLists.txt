cmake_minimum_required(VERSION 3.20)
project(ascentopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ASCENTOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ASCENTOPT_BUILD_TESTS "Build the test suite" ON)
option(ASCENTOPT_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
# Per-test time limit in seconds: the sanitizer build runs the optimiser
# tests several times slower (the RABCC optimum about 500 s on an idle
# 2-core machine), so scripts/sanitize.sh raises it.
set(ASCENTOPT_TEST_TIMEOUT 600 CACHE STRING "ctest time limit per test, seconds")

add_compile_options(-Wall -Wextra -Wpedantic)
if(ASCENTOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_path(NLOPT_INCLUDE_DIR nlopt.hpp REQUIRED)
find_library(NLOPT_CXX_LIBRARY NAMES nlopt_cxx nlopt REQUIRED)
include(cmake/ascentoptNLopt.cmake)  # ascentopt::nlopt, from the two above

include(GNUInstallDirs)
# The headers install under include/ascentopt/ with their folders (core/,
# optim/, problems/...), so their own includes ("core/scalar.hpp") resolve
# from there as they do from the source root in the build.
set(ASCENTOPT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/ascentopt)

add_library(ascentopt_core
  core/integrator.cpp
  core/energy.cpp
  core/failures.cpp
  core/guidance.cpp
  core/simulate.cpp)
target_include_directories(ascentopt_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${ASCENTOPT_INSTALL_INCLUDEDIR}>)
target_link_libraries(ascentopt_core PUBLIC Eigen3::Eigen)
target_compile_features(ascentopt_core PUBLIC cxx_std_20)  # the headers' requirement, for consumers too

add_library(ascentopt_optim optim/ipopt_solver.cpp optim/box_search.cpp)
target_include_directories(ascentopt_optim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${ASCENTOPT_INSTALL_INCLUDEDIR}>
  PRIVATE ${NLOPT_INCLUDE_DIR})
target_link_libraries(ascentopt_optim PUBLIC ascentopt_core PkgConfig::IPOPT PRIVATE ascentopt::nlopt)

# One folder per mission kind, plus the shared config reading and result
# writing in problems/common/ (docs/design.md maps them). A benchmark is one
# model file in problems/benchmarks/ plus its line in registry.cpp.
file(GLOB ASCENTOPT_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/problems/benchmarks/*.cpp)
add_library(ascentopt_problems
  ${ASCENTOPT_BENCHMARK_SOURCES}
  problems/common/config_reader.cpp
  problems/common/csv_table.cpp
  problems/common/html_report.cpp
  problems/common/optimize_section.cpp
  problems/common/outputs.cpp
  problems/common/report.cpp
  problems/common/staging.cpp
  problems/ascent/mission_config.cpp
  problems/ascent/ascent_ocp.cpp
  problems/ascent/compare.cpp
  problems/launch3d/launch3d_config.cpp
  problems/launch3d/launch3d_ocp.cpp
  problems/power_limited/power_limited.cpp
  problems/tuning/tune.cpp
  problems/study/study.cpp
  problems/study/study_plots.cpp
  problems/study/study_runner.cpp)
target_link_libraries(ascentopt_problems PUBLIC ascentopt_core ascentopt_optim yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)

# The names a consumer links, the same in this build (add_subdirectory) as
# from the installed package (find_package(ascentopt), see the install
# rules at the end).
foreach(lib core optim problems)
  set_target_properties(ascentopt_${lib} PROPERTIES EXPORT_NAME ${lib})
  add_library(ascentopt::${lib} ALIAS ascentopt_${lib})
endforeach()

# The macro benchmark harness behind `ascentopt bench` (process isolation,
# tables); the Google Benchmark micro benchmarks sit beside it.
add_library(ascentopt_bench_suite bench/bench_suite.cpp)
target_link_libraries(ascentopt_bench_suite PUBLIC ascentopt_problems)

# One file per subcommand (app/<name>_command.cpp) plus main.cpp's list.
file(GLOB ASCENTOPT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/*.cpp)
add_executable(ascentopt ${ASCENTOPT_APP_SOURCES})
target_compile_definitions(ascentopt PRIVATE ASCENTOPT_VERSION="${PROJECT_VERSION}")
target_link_libraries(ascentopt PRIVATE ascentopt_bench_suite CLI11::CLI11 fmt::fmt)
# Studies across machines: `mpirun -n N ascentopt study ...` spreads the
# cases over the ranks when the binary is built with MPI; without it a
# study runs on the cores of one machine (--jobs).
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(ASCENTOPT_WITH_MPI "Build ascentopt study with MPI (OpenMPI)" ON "MPI_CXX_FOUND" OFF)
if(ASCENTOPT_WITH_MPI)
  target_link_libraries(ascentopt PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ascentopt PRIVATE ASCENTOPT_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
set_target_properties(ascentopt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(ASCENTOPT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # tests/ mirrors the source tree; each *_test.cpp is one executable.
  file(GLOB_RECURSE ASCENTOPT_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
  foreach(src ${ASCENTOPT_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ascentopt_bench_suite GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      ASCENTOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ASCENTOPT_BINARY="$<TARGET_FILE:ascentopt>")
    add_dependencies(${name} ascentopt)
    if(ASCENTOPT_WITH_MPI)
      target_compile_definitions(${name} PRIVATE ASCENTOPT_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
    endif()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT ${ASCENTOPT_TEST_TIMEOUT})
  endforeach()
  # The browser test reads Chromium's screenshot.
  find_package(PNG REQUIRED)
  target_link_libraries(report_command_test PRIVATE PNG::PNG)

  # The installed package: installs this build into a temporary prefix and
  # builds and runs tests/install/consumer against it with find_package
  # (tests/install/install_package.cmake). A sanitizer build's libraries
  # need the sanitizer runtimes at the consumer's link too.
  set(ASCENTOPT_CONSUMER_CXX_FLAGS ${CMAKE_CXX_FLAGS})
  set(ASCENTOPT_CONSUMER_LINKER_FLAGS ${CMAKE_EXE_LINKER_FLAGS})
  if(ASCENTOPT_SANITIZE)
    list(APPEND ASCENTOPT_CONSUMER_CXX_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer)
    list(APPEND ASCENTOPT_CONSUMER_LINKER_FLAGS -fsanitize=address,undefined)
  endif()
  list(JOIN ASCENTOPT_CONSUMER_CXX_FLAGS " " ASCENTOPT_CONSUMER_CXX_FLAGS)
  list(JOIN ASCENTOPT_CONSUMER_LINKER_FLAGS " " ASCENTOPT_CONSUMER_LINKER_FLAGS)
  add_test(NAME install.consumer COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=$<CONFIG>
    "-DCXX_FLAGS=${ASCENTOPT_CONSUMER_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${ASCENTOPT_CONSUMER_LINKER_FLAGS}"
    -DVERSION=${PROJECT_VERSION}
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -P ${PROJECT_SOURCE_DIR}/tests/install/install_package.cmake)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 600 LABELS install)
endif()

if(ASCENTOPT_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(ascentopt_microbench bench/micro_bench.cpp)
    target_link_libraries(ascentopt_microbench PRIVATE ascentopt_problems benchmark::benchmark)
  endif()
endif()

option(ASCENTOPT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(ASCENTOPT_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install: the binary, the three libraries with their public headers and a
# CMake package (find_package(ascentopt CONFIG) -> ascentopt::core,
# ascentopt::optim, ascentopt::problems), the configs and the docs.
#   cmake --install build --prefix <dir>
# ascentopt_bench_suite is the CLI's internal harness and stays out.
include(CMakePackageConfigHelpers)
set(ASCENTOPT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ascentopt)
install(TARGETS ascentopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ascentopt_core ascentopt_optim ascentopt_problems EXPORT ascentoptTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY core optim problems DESTINATION ${ASCENTOPT_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT ascentoptTargets NAMESPACE ascentopt:: DESTINATION ${ASCENTOPT_INSTALL_CMAKEDIR})
# A static ascentopt_optim leaves its private NLopt to the consumer's link.
get_target_property(ASCENTOPT_OPTIM_TYPE ascentopt_optim TYPE)
if(ASCENTOPT_OPTIM_TYPE STREQUAL "STATIC_LIBRARY")
  set(ASCENTOPT_STATIC_OPTIM TRUE)
else()
  set(ASCENTOPT_STATIC_OPTIM FALSE)
endif()
configure_package_config_file(cmake/ascentoptConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ascentoptConfig.cmake
  INSTALL_DESTINATION ${ASCENTOPT_INSTALL_CMAKEDIR})
# 0.y: a consumer asking for 0.1 takes any 0.1.z, not 0.2.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ascentoptConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/ascentoptConfig.cmake
  ${PROJECT_BINARY_DIR}/ascentoptConfigVersion.cmake
  cmake/ascentoptNLopt.cmake
  DESTINATION ${ASCENTOPT_INSTALL_CMAKEDIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ascentopt/configs)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
