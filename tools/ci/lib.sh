# tools/ci/lib.sh: shared helpers of .ci/run and tools/ci/*.sh (sourced, not run).
#
#   ci_say MSG...            prints "[$CI_TAG] MSG"
#   ci_die MSG...            prints it to stderr and exits 1
#   ci_ensure_packages P...  installs the Debian packages P that are missing (apt-get, as
#                            root or through sudo); does nothing when all are installed.
#                            EXODYN_SKIP_PACKAGES=1 skips the check (as in tools/setup.sh).
#   ci_duration SECONDS      "1 min 23 s"

ci_say() { printf '[%s] %s\n' "${CI_TAG:-ci}" "$*"; }
ci_die() { printf '[%s] ERROR: %s\n' "${CI_TAG:-ci}" "$*" >&2; exit 1; }

ci_installed() { [[ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" == installed ]]; }

ci_ensure_packages() {
  if [[ "${EXODYN_SKIP_PACKAGES:-0}" == 1 ]]; then
    ci_say "EXODYN_SKIP_PACKAGES=1: not checking for $*"
    return 0
  fi
  command -v dpkg-query >/dev/null ||
    ci_die "dpkg-query not found: install the equivalents of: $* (then EXODYN_SKIP_PACKAGES=1)"
  local missing=() p
  for p in "$@"; do ci_installed "$p" || missing+=("$p"); done
  if [[ ${#missing[@]} -eq 0 ]]; then
    return 0
  fi
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || ci_die "not root and no sudo: as root, apt-get install ${missing[*]}"
    sudo=(sudo)
  fi
  local start=$SECONDS
  ci_say "installing missing packages: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
  for p in "${missing[@]}"; do ci_installed "$p" || ci_die "package $p is still not installed"; done
  ci_say "packages installed in $(ci_duration $((SECONDS - start)))"
}

ci_duration() {
  local s=$1
  if ((s >= 60)); then printf '%d min %02d s' $((s / 60)) $((s % 60)); else printf '%d s' "$s"; fi
}
