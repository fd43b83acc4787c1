#!/usr/bin/env bash
# Lists every subcommand of a built furrow binary, read from its own --help, one a line:
# "PATH<TAB>DESCRIPTION" with PATH the words after `furrow` (e.g. "calibrate mono"), parents first.
# The man pages (packaging/make-manpages.sh) and docs/cli.md (docs/make-cli-reference.sh) both use
# it, so a subcommand added anywhere appears in both without editing either script.
# Usage: furrow-commands.sh FURROW_BINARY
set -euo pipefail
bin=${1:?usage: furrow-commands.sh FURROW_BINARY}

# The "Subcommands:" section of CLI11's help: two-space indent, name, two or more spaces, text.
subcommands_of() {
  "$bin" "$@" --help | awk '
    /^Subcommands:/ { in_section = 1; next }
    in_section && /^[^ ]/ { in_section = 0 }
    in_section && /^  [^ ]/ {
      name = $1
      desc = $0; sub(/^  [^ ]+ +/, "", desc)
      print name "\t" desc
    }'
}

walk() {
  local name desc
  while IFS=$'\t' read -r name desc; do
    [ -n "$name" ] || continue
    printf '%s\t%s\n' "${*:+$* }$name" "$desc"
    walk "$@" "$name"
  done < <(subcommands_of "$@")
}

walk
