# libFuzzer target for the mission loader. Needs clang; built by
# scripts/fuzz.sh into build-fuzz/:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DASCENTOPT_FUZZ=ON \
#     -DASCENTOPT_BUILD_TESTS=OFF -DASCENTOPT_BUILD_BENCH=OFF
#   cmake --build build-fuzz --target config_fuzzer
# The sources it needs are compiled here rather than linked from the project
# libraries, so that all of them carry the fuzzer's coverage instrumentation
# and the sanitizers whatever the rest of the build uses.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ASCENTOPT_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

file(GLOB ASCENTOPT_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.cpp)
set(ASCENTOPT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

add_executable(config_fuzzer
  config_fuzzer.cpp
  ${ASCENTOPT_FUZZ_CORE_SOURCES}
  ${CMAKE_SOURCE_DIR}/problems/common/config_reader.cpp
  ${CMAKE_SOURCE_DIR}/problems/ascent/mission_config.cpp)
target_include_directories(config_fuzzer PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_options(config_fuzzer PRIVATE ${ASCENTOPT_FUZZ_FLAGS})
target_link_options(config_fuzzer PRIVATE ${ASCENTOPT_FUZZ_FLAGS})
target_link_libraries(config_fuzzer PRIVATE yaml-cpp fmt::fmt Eigen3::Eigen)
set_target_properties(config_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
