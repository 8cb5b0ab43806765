# The Python package's tests (pytest, in the venv of Python_EXECUTABLE), as CTest tests
# python.<file> labelled "python"; included by python/CMakeLists.txt with EXODYN_BUILD_TESTS.
# They import the package from <build>/python and compare with <build>/bin/exosim.

execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest"
                RESULT_VARIABLE _exodyn_have_pytest OUTPUT_QUIET ERROR_QUIET)
if(NOT _exodyn_have_pytest EQUAL 0)
  message(WARNING "EXODYN_BUILD_PYTHON: pytest not found for ${Python_EXECUTABLE}: the python.* tests are "
                  "not registered (pip install pytest in that environment, or run tools/setup.sh)")
  return()
endif()

set(_exodyn_py_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
  "EXODYN_EXOSIM=$<TARGET_FILE:exosim>"
  "EXODYN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "EXODYN_BINARY_DIR=${CMAKE_BINARY_DIR}"
  "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1")

foreach(name library config simulate batch lifetime notebook sweep)
  add_test(NAME python.${name}
           COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT "${_exodyn_py_env}")
endforeach()

# pip wheel . (scikit-build-core, without build isolation: the venv has its requirements),
# then the wheel installed into a fresh venv and imported there.
add_test(NAME python.wheel
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/wheel_smoke.sh" "${Python_EXECUTABLE}" "${PROJECT_SOURCE_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/wheel")
set_tests_properties(python.wheel PROPERTIES LABELS python TIMEOUT 900)
