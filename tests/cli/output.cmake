# cli tests of output (included by tests/cli/CMakeLists.txt, which defines exosim_usage_test, RUN_EXOSIM, EXOSIM_TEST_PYTHON, EXOSIM_EXAMPLES_DIR).
