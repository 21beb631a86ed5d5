# NLopt as the imported target ascentopt::nlopt, found by its header and
# library (Debian keeps NLopt's own CMake files in cmake/nlopt_cxx/, where
# find_package(NLopt) does not look). The top-level CMakeLists links it
# PRIVATE to ascentopt_optim; the libraries are static, so a program linking
# the installed ascentopt::optim still needs it at its link, and the package
# config (ascentoptConfig.cmake) includes this file for that. Not part of the
# package's interface: link ascentopt::optim, never this target.
if(NOT TARGET ascentopt::nlopt)
  find_path(NLOPT_INCLUDE_DIR nlopt.hpp)
  find_library(NLOPT_CXX_LIBRARY NAMES nlopt_cxx nlopt)
  if(NLOPT_INCLUDE_DIR AND NLOPT_CXX_LIBRARY)
    add_library(ascentopt::nlopt UNKNOWN IMPORTED)
    set_target_properties(ascentopt::nlopt PROPERTIES
      IMPORTED_LOCATION "${NLOPT_CXX_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${NLOPT_INCLUDE_DIR}")
  endif()
endif()
