# Fallback for exodyn::sim when SUNDIALS' CMake package (SUNDIALSConfig.cmake) is not
# installed: finds CVODE 6's headers and CVODES' library directly. libsundials_cvodes bundles the
# modules exodyn::sim uses (serial vector, dense matrix and linear solver, SPGMR, fixed-point
# nonlinear solver), so each SUNDIALS::<component> of EXODYN_SUNDIALS_COMPONENTS becomes an
# imported target for that one library; SUNDIALS::arkode is ARKODE's own library
# (libsundials_arkode.so.5 of SUNDIALS 6, Debian: libsundials-arkode5), for `method: erk`.
#
# tools/setup.sh --only exosim relies on it: on Debian it installs the runtime package
# libsundials-cvodes6 and unpacks the headers of libsundials-dev under build/_deps/ without
# installing that package, whose dependencies (MPI, PETSc, hypre, gfortran: about 190
# packages) exosim does not use. Hints: EXODYN_CVODE_INCLUDE_DIR, EXODYN_CVODE_LIBRARY,
# EXODYN_ARKODE_LIBRARY.
# An installed exodyn built this way still needs the full SUNDIALS package for
# find_package(exodyn COMPONENTS sim).
#
# Sets SUNDIALS_FOUND and SUNDIALS_VERSION.
find_path(EXODYN_CVODE_INCLUDE_DIR NAMES cvode/cvode.h sundials/sundials_config.h
          DOC "Directory holding cvode/cvode.h (SUNDIALS 6)")
find_library(EXODYN_CVODE_LIBRARY NAMES sundials_cvodes libsundials_cvodes.so.6
             DOC "libsundials_cvodes (CVODES of SUNDIALS 6: CVODE with sensitivities)")
find_library(EXODYN_ARKODE_LIBRARY NAMES sundials_arkode libsundials_arkode.so.5
             DOC "libsundials_arkode (ARKODE 5 of SUNDIALS 6)")
set(SUNDIALS_FOUND FALSE)
if(EXODYN_CVODE_INCLUDE_DIR AND EXODYN_CVODE_LIBRARY AND EXODYN_ARKODE_LIBRARY
   AND EXISTS "${EXODYN_CVODE_INCLUDE_DIR}/sundials/sundials_config.h")
  file(STRINGS "${EXODYN_CVODE_INCLUDE_DIR}/sundials/sundials_config.h" _exodyn_sundials_version
       REGEX "^#define SUNDIALS_VERSION \"[0-9.]+\"")
  if(_exodyn_sundials_version MATCHES "\"(([0-9]+)\\.[0-9.]+)\"" AND CMAKE_MATCH_2 EQUAL 6)
    set(SUNDIALS_VERSION "${CMAKE_MATCH_1}")
    set(SUNDIALS_FOUND TRUE)
    foreach(_exodyn_component IN LISTS EXODYN_SUNDIALS_COMPONENTS)
      if(NOT TARGET SUNDIALS::${_exodyn_component})
        set(_exodyn_library "${EXODYN_CVODE_LIBRARY}")
        if(_exodyn_component STREQUAL "arkode")
          set(_exodyn_library "${EXODYN_ARKODE_LIBRARY}")
        endif()
        add_library(SUNDIALS::${_exodyn_component} UNKNOWN IMPORTED)
        set_target_properties(SUNDIALS::${_exodyn_component} PROPERTIES
          IMPORTED_LOCATION "${_exodyn_library}"
          INTERFACE_INCLUDE_DIRECTORIES "${EXODYN_CVODE_INCLUDE_DIR}")
      endif()
    endforeach()
    message(STATUS "exodyn::sim: SUNDIALS ${SUNDIALS_VERSION} CVODE from ${EXODYN_CVODE_INCLUDE_DIR} "
                   "and ${EXODYN_CVODE_LIBRARY} (no SUNDIALSConfig.cmake)")
  endif()
endif()
