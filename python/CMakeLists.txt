# exodyn's Python package: the extension module exodyn._exodyn (nanobind) and the package
# python/exodyn, built in two ways from this one file:
#   - in the main build (tools/setup.sh: -DEXODYN_BUILD_PYTHON=ON -DPython_EXECUTABLE=<venv>/bin/python):
#     the package is assembled in <build>/python/exodyn, which the venv and the python.* tests import;
#   - by scikit-build-core (pip install . / pip wheel ., pyproject.toml): installed into the wheel
#     (install component "python").
# nanobind comes from the Python environment (pip install nanobind): `python -m nanobind --cmake_dir`.
# Links exosim_run: configs are loaded and run by exosim's own code (src/cli).

if(NOT TARGET exosim_run)
  message(FATAL_ERROR "EXODYN_BUILD_PYTHON needs exosim_run (EXODYN_BUILD_CLI=ON and EXODYN_WITH_SIM=ON)")
endif()

find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_VARIABLE _exodyn_nanobind_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _exodyn_nanobind_rc)
  if(NOT _exodyn_nanobind_rc EQUAL 0)
    message(FATAL_ERROR "EXODYN_BUILD_PYTHON: nanobind not found for ${Python_EXECUTABLE} "
                        "(pip install nanobind in that environment, or run tools/setup.sh)")
  endif()
  set(nanobind_DIR "${_exodyn_nanobind_dir}")
endif()
find_package(nanobind CONFIG REQUIRED)

# The static libraries go into a shared object.
set_target_properties(exosim_core exosim_run PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NOMINSIZE: the module keeps the build type's -O3 (nanobind's default -Os makes Eigen code several times slower).
nanobind_add_module(_exodyn NB_STATIC NOMINSIZE
  src/module.cpp
  src/bind_library.cpp
  src/bind_sim.cpp
  src/bind_sweep.cpp
)
target_link_libraries(_exodyn PRIVATE exosim_run)
target_compile_features(_exodyn PRIVATE cxx_std_17)

# The package in the build tree: <build>/python/exodyn = python/exodyn/* + _exodyn.so + stubs.
set(EXODYN_PY_PACKAGE_DIR "${CMAKE_BINARY_DIR}/python/exodyn")
set_target_properties(_exodyn PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${EXODYN_PY_PACKAGE_DIR}")
file(GLOB _exodyn_py_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/exodyn/*.py"
     "${CMAKE_CURRENT_SOURCE_DIR}/exodyn/py.typed")
set(_exodyn_py_copies)
foreach(src IN LISTS _exodyn_py_sources)
  get_filename_component(name "${src}" NAME)
  add_custom_command(OUTPUT "${EXODYN_PY_PACKAGE_DIR}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different "${src}" "${EXODYN_PY_PACKAGE_DIR}/${name}"
                     DEPENDS "${src}" VERBATIM)
  list(APPEND _exodyn_py_copies "${EXODYN_PY_PACKAGE_DIR}/${name}")
endforeach()
add_custom_target(exodyn_python_files ALL DEPENDS ${_exodyn_py_copies})
add_dependencies(_exodyn exodyn_python_files)

# Type stubs of the extension (nanobind's stubgen, run on the built module).
nanobind_add_stub(_exodyn_stub
  MODULE exodyn._exodyn
  OUTPUT "${EXODYN_PY_PACKAGE_DIR}/_exodyn.pyi"
  PYTHON_PATH "${CMAKE_BINARY_DIR}/python"
  DEPENDS _exodyn exodyn_python_files
)

if(SKBUILD)
  install(TARGETS _exodyn LIBRARY DESTINATION exodyn COMPONENT python)
  install(FILES ${_exodyn_py_sources} "${EXODYN_PY_PACKAGE_DIR}/_exodyn.pyi" DESTINATION exodyn COMPONENT python)
endif()

if(EXODYN_BUILD_TESTS)
  add_subdirectory("${PROJECT_SOURCE_DIR}/tests/python" "${CMAKE_BINARY_DIR}/tests/python")
endif()
if(EXODYN_BUILD_BENCH OR EXODYN_BUILD_TESTS)
  # bench/python: the Python call overhead beside the C++ call, and simulate_batch's scaling
  # (a brief run here, as for the C++ benchmarks; real figures: run the script, docs/python.md).
  add_test(NAME bench.python
           COMMAND "${Python_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/bench/python/bench_python.py" --brief)
  set_tests_properties(bench.python PROPERTIES LABELS bench
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
