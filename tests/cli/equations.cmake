# cli tests of equations (included by tests/cli/CMakeLists.txt, which defines exosim_usage_test, RUN_EXOSIM, EXOSIM_TEST_PYTHON, EXOSIM_EXAMPLES_DIR).
#
#   cli.usage.equations_*        the command line: exit codes and messages
#   cli.equations.numbers.*      the printed equations (--format sympy) with a config's numbers
#                                substituted against `exosim eval` (check_equations.py numbers)
#   cli.equations.oracle.*       symbolic agreement with tools/oracle/lagrange.py
#   cli.equations.single         --links 1 is docs/model.md's corrected (8)-(10)
#   cli.equations.latex          the LaTeX and Markdown are balanced (compiled if pdflatex is)
#   cli.equations.io             -o: atomic, exit 4 and no file when it cannot be written
#   cli.equations.docs           docs/equations.md shows the one-link output verbatim
# The check_equations.py tests need SymPy in Debian's python3 (python3-sympy); without it
# they are skipped, with a message here.

exosim_usage_test(equations_help 0 stdout "Usage: exosim equations" equations --help)
exosim_usage_test(equations_help_parents 0 stdout "--parents" equations --help)
exosim_usage_test(equations_links_1 0 stdout "= Mφ₁" equations --links 1)
exosim_usage_test(equations_config 0 stdout "1 'thigh': parent base; spring k₁, damper c₁"
  equations ${EXOSIM_EXAMPLES_DIR}/three_link.yaml)
exosim_usage_test(equations_none 2 stderr "exosim equations: give one of CONFIG, --links N or --parents P"
  equations)
exosim_usage_test(equations_links_0 2 stderr "exosim equations: --links must be 1..50, found 0"
  equations --links 0)
exosim_usage_test(equations_links_51 2 stderr "--links must be 1..50, found 51" equations --links 51)
exosim_usage_test(equations_links_word 2 stderr "--links" equations --links two)
exosim_usage_test(equations_links_and_config 2 stderr "give only one of CONFIG, --links N or --parents P"
  equations good/defaults.yaml --links 2)
exosim_usage_test(equations_parents_and_config 2 stderr "give only one of"
  equations good/defaults.yaml --parents 0,1)
exosim_usage_test(equations_links_and_parents 2 stderr "excludes" equations --links 2 --parents 0,1)
exosim_usage_test(equations_parents_later 2 stderr
  "--parents: link 2 has parent 2, which is not an earlier link (0 = the base, or 1..1)"
  equations --parents 0,2)
exosim_usage_test(equations_parents_first 2 stderr "--parents: link 1 has parent 1" equations --parents 1)
exosim_usage_test(equations_parents_syntax 2 stderr "--parents: item 2 is 'x'" equations --parents 0,x)
exosim_usage_test(equations_parents_empty_item 2 stderr "--parents: item 3 is ''" equations --parents 0,1,,2)
exosim_usage_test(equations_parents_negative 2 stderr "--parents: item 1 is '-1'" equations --parents=-1)
exosim_usage_test(equations_bad_format 2 stderr
  "--format must be text, latex, markdown or sympy, found 'xml'" equations --links 1 --format xml)
exosim_usage_test(equations_fragment_not_latex 2 stderr "--fragment goes with --format latex"
  equations --links 1 --fragment)
exosim_usage_test(equations_bad_gravity 2 stderr "--gravity must be an axis" equations --links 1 --gravity up)
exosim_usage_test(equations_set_without_config 2 stderr "--set needs a CONFIG"
  equations --links 1 --set links[0].mass=2)
exosim_usage_test(equations_missing_file 4 stderr
  "exosim: cannot read 'bad/no_such_file.yaml': No such file or directory" equations bad/no_such_file.yaml)
exosim_usage_test(equations_bad_config 2 stderr "bad/out_of_range.yaml:4:11: links[0].mass: must be > 0"
  equations bad/out_of_range.yaml)
exosim_usage_test(equations_unwritable 4 stderr "exosim: cannot write 'no_such_dir/eq.txt'"
  equations --links 1 -o no_such_dir/eq.txt)
exosim_usage_test(equations_gravity_x 0 stdout "K_ψ[1] = −γ₁ g l₁ sin ψ₁ cos φ₁   (G1)"
  equations --links 1 --gravity -x)
set(EXOSIM_USAGE_DEFS "-DSTDIN=${CMAKE_CURRENT_SOURCE_DIR}/good/defaults.yaml")
exosim_usage_test(equations_stdin 0 stdout "Equations of motion of a 2-link chain (<stdin>)" equations -)
unset(EXOSIM_USAGE_DEFS)
if(EXISTS /dev/full)
  set(EXOSIM_USAGE_DEFS "-DSTDOUT_FILE=/dev/full")
  exosim_usage_test(equations_stdout_full 4 stderr "exosim: cannot write standard output"
    equations --links 2)
  unset(EXOSIM_USAGE_DEFS)
endif()

if(NOT DEFINED EXOSIM_TEST_PYTHON)
  return()
endif()
execute_process(COMMAND ${EXOSIM_TEST_PYTHON} -c "import sympy, yaml"
                RESULT_VARIABLE exosim_no_sympy OUTPUT_QUIET ERROR_QUIET)
if(NOT exosim_no_sympy EQUAL 0)
  message(STATUS "tests/cli: SymPy or PyYAML missing in ${EXOSIM_TEST_PYTHON} (python3-sympy, "
                 "python3-yaml); the cli.equations.* tests are skipped")
  return()
endif()

set(CHECK_EQUATIONS ${CMAKE_CURRENT_SOURCE_DIR}/check_equations.py)
set(EQUATIONS_WORK ${CMAKE_CURRENT_BINARY_DIR}/equations_work)

# The printed equations with each config's numbers against exosim eval.
foreach(example IN ITEMS one_link three_link two_legs)
  add_test(NAME cli.equations.numbers.${example}
    COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> numbers
            ${EXOSIM_EXAMPLES_DIR}/${example}.yaml)
endforeach()
foreach(config IN ITEMS tree_state defaults)
  add_test(NAME cli.equations.numbers.${config}
    COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> numbers
            ${CMAKE_CURRENT_SOURCE_DIR}/good/${config}.yaml)
endforeach()
# The symbolic --links / --parents output, on configs of that topology written by the test.
foreach(n IN ITEMS 1 2 3)
  add_test(NAME cli.equations.numbers.links${n}
    COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> numbers-topology
            --links ${n} ${EQUATIONS_WORK}/links${n})
endforeach()
add_test(NAME cli.equations.numbers.tree
  COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> numbers-topology
          --parents 0,1,2,0,4,5 ${EQUATIONS_WORK}/tree)

# Symbolic agreement with the independent derivation from T, V and R.
foreach(parents IN ITEMS 0 0,1)
  string(REPLACE "," "_" name "${parents}")
  add_test(NAME cli.equations.oracle.p${name}
    COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> oracle ${parents})
endforeach()

add_test(NAME cli.equations.single
  COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> single)
add_test(NAME cli.equations.latex
  COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> latex ${EQUATIONS_WORK}/latex)
add_test(NAME cli.equations.io
  COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> io ${EQUATIONS_WORK}/io)
add_test(NAME cli.equations.docs
  COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_EQUATIONS} $<TARGET_FILE:exosim> docs
          ${CMAKE_CURRENT_SOURCE_DIR}/../../docs/equations.md)
