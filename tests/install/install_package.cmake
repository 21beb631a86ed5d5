# The ctest install.consumer (label install, registered in the top-level
# CMakeLists.txt): installs the build BINARY_DIR into a fresh prefix,
# checks what landed there (bin/ascentopt --version, headers, libraries,
# package files, configs, docs), then configures, builds and runs
# tests/install/consumer against it with find_package(ascentopt) and
# compares the program's output with EXPECTED_OUTPUT. Everything happens in
# a folder of its own under BINARY_DIR, removed at the end, failed or not.
#   cmake -DBINARY_DIR=<build> -DSOURCE_DIR=<source> -DGENERATOR=<generator>
#         -DCXX_COMPILER=<c++> -DVERSION=<x.y.z> -DLIBDIR=<lib>
#         [-DMAKE_PROGRAM=...] [-DBUILD_TYPE=...] [-DCXX_FLAGS=...]
#         [-DEXE_LINKER_FLAGS=...] [-DEXPECTED_OUTPUT=...] -P install_package.cmake
cmake_minimum_required(VERSION 3.20)

foreach(var BINARY_DIR SOURCE_DIR GENERATOR CXX_COMPILER VERSION LIBDIR)
  if("${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_package.cmake: -D${var}=... is required")
  endif()
endforeach()

# The 7-region density at 30 km (layer 3, eqs 50-52) and configs/delta2.yaml's
# liftoff mass: 2032.1 kg payload + 9 GEMs of 13080 kg + 101900 + 6953 + 2141 kg.
if(NOT DEFINED EXPECTED_OUTPUT)
  set(EXPECTED_OUTPUT [[density at 30 km: 0.0177267 kg/m^3
Delta II (thesis Table 5.6, Appendix D deck): 5 stages, liftoff mass 230746.1 kg]])
endif()

string(TIMESTAMP stamp "%Y%m%d%H%M%S")
while(TRUE)
  string(RANDOM LENGTH 8 suffix)
  set(work "${BINARY_DIR}/install-test-${stamp}-${suffix}")
  if(NOT EXISTS "${work}")
    break()
  endif()
endwhile()
file(MAKE_DIRECTORY "${work}")
set(prefix "${work}/prefix")
message(STATUS "install test folder: ${work}")

function(fail what)
  file(REMOVE_RECURSE "${work}")
  message(FATAL_ERROR "install test: ${what}")
endfunction()

# Runs a command; on a non-zero exit fails with its output.
macro(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE run_rc OUTPUT_VARIABLE run_out ERROR_VARIABLE run_out)
  if(NOT run_rc EQUAL 0)
    fail("${what} failed (${run_rc}):\n${run_out}")
  endif()
endmacro()

set(config_args "")
if(NOT "${BUILD_TYPE}" STREQUAL "")
  set(config_args --config "${BUILD_TYPE}")
endif()

run("cmake --install" "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${prefix}" ${config_args})

foreach(file
    bin/ascentopt
    include/ascentopt/core/scalar.hpp
    include/ascentopt/optim/nlp.hpp
    include/ascentopt/problems/common/config_reader.hpp
    include/ascentopt/problems/ascent/mission_config.hpp
    ${LIBDIR}/cmake/ascentopt/ascentoptConfig.cmake
    ${LIBDIR}/cmake/ascentopt/ascentoptConfigVersion.cmake
    ${LIBDIR}/cmake/ascentopt/ascentoptTargets.cmake
    share/ascentopt/configs/delta2.yaml
    share/doc/ascentopt/README.md
    share/doc/ascentopt/design.md)
  if(NOT EXISTS "${prefix}/${file}")
    fail("${file} is not installed")
  endif()
endforeach()
foreach(lib core optim problems)
  file(GLOB found "${prefix}/${LIBDIR}/*ascentopt_${lib}.*")
  if(NOT found)
    fail("the library ascentopt_${lib} is not installed in ${LIBDIR}/")
  endif()
endforeach()
file(GLOB source_configs RELATIVE "${SOURCE_DIR}/configs" "${SOURCE_DIR}/configs/*")
file(GLOB installed_configs RELATIVE "${prefix}/share/ascentopt/configs" "${prefix}/share/ascentopt/configs/*")
list(SORT source_configs)
list(SORT installed_configs)
if(NOT "${source_configs}" STREQUAL "${installed_configs}")
  fail("share/ascentopt/configs holds '${installed_configs}', not configs/'s '${source_configs}'")
endif()

run("ascentopt --version" "${prefix}/bin/ascentopt" --version)
string(STRIP "${run_out}" version_out)
if(NOT "${version_out}" STREQUAL "ascentopt ${VERSION}")
  fail("bin/ascentopt --version printed '${version_out}', not 'ascentopt ${VERSION}'")
endif()

set(build "${work}/consumer-build")
set(configure_args -S "${SOURCE_DIR}/tests/install/consumer" -B "${build}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")
if(NOT "${MAKE_PROGRAM}" STREQUAL "")
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(NOT "${BUILD_TYPE}" STREQUAL "")
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
run("configuring the consumer" "${CMAKE_COMMAND}" ${configure_args})
# It must have found the package just installed, not another one.
file(STRINGS "${build}/CMakeCache.txt" found_dir REGEX "^ascentopt_DIR:")
string(REGEX REPLACE "^ascentopt_DIR:[A-Z]+=" "" found_dir "${found_dir}")
if(NOT "${found_dir}" STREQUAL "${prefix}/${LIBDIR}/cmake/ascentopt")
  fail("the consumer found ascentopt in '${found_dir}', not in ${prefix}/${LIBDIR}/cmake/ascentopt")
endif()
run("building the consumer" "${CMAKE_COMMAND}" --build "${build}" ${config_args})

set(program "${build}/ascentopt_consumer")
if(NOT EXISTS "${program}" AND NOT "${BUILD_TYPE}" STREQUAL "")
  set(program "${build}/${BUILD_TYPE}/ascentopt_consumer")  # multi-config generators
endif()
run("running the consumer" "${program}" "${prefix}/share/ascentopt/configs/delta2.yaml")
string(STRIP "${run_out}" consumer_out)
message(STATUS "consumer output:\n${consumer_out}")
if(NOT "${consumer_out}" STREQUAL "${EXPECTED_OUTPUT}")
  fail("the consumer printed\n${consumer_out}\nnot\n${EXPECTED_OUTPUT}")
endif()

file(REMOVE_RECURSE "${work}")
message(STATUS "install test passed")
