#!/bin/sh
# Compiler launcher of exodyn_header_check (tests/CMakeLists.txt): runs the compile command
# it is given with -fsyntax-only (parse and check, no code), then creates the empty object
# file named by -o, which the build tool expects. Usage: sh exodynSyntaxOnly.sh COMPILER ARGS...
out=
prev=
for arg in "$@"; do
  if [ "$prev" = "-o" ]; then out=$arg; fi
  prev=$arg
done
"$@" -fsyntax-only || exit
if [ -n "$out" ]; then : >"$out"; fi
