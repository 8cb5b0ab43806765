#!/usr/bin/env bash
# tools/ci/latex.sh: compiles the LaTeX that `exosim equations --format latex` prints for a
# three-link system with Debian's TeX (the test cli.equations.latex compiles it when
# pdflatex is installed, and otherwise only checks that it is balanced).
#
#   bash tools/ci/latex.sh
#
# Installs texlive-latex-base when missing (CI only: tools/setup.sh does not, TeX being
# large), then runs cli.equations.latex in build/ and requires that it compiled the
# document. Needs a build from tools/setup.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
CI_TAG=latex
source tools/ci/lib.sh

ci_ensure_packages texlive-latex-base
command -v pdflatex >/dev/null || ci_die "pdflatex not found after installing texlive-latex-base"
# The test looks for pdflatex at run time, so no reconfiguration is needed.
log=$(ctest --test-dir build --output-on-failure -V -R '^cli\.equations\.latex$' 2>&1) || {
  printf '%s\n' "$log"
  ci_die "cli.equations.latex failed"
}
printf '%s\n' "$log" | grep -F -- "balanced and compiled by pdflatex" ||
  { printf '%s\n' "$log"; ci_die "cli.equations.latex did not compile the document"; }
ci_say "the three-link equations compile with $(pdflatex --version | head -n 1)"
