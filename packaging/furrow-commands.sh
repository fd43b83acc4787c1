#!/usr/bin/env bash
# Lists every subcommand of a built furrow binary, read from its own --help, one a line:
# "PATH<TAB>DESCRIPTION" with PATH the words after `furrow` (e.g. "calibrate mono"), parents first.
# The man pages (packaging/make-manpages.sh) and docs/cli.md (docs/make-cli-reference.sh) both use
# it, so a subcommand added anywhere appears in both without editing either script.
# With HELP_DIR, each command's --help text is also kept there as furrow[-SUB...].txt (what the man
# pages are made from: every help text is then read once).
# Usage: furrow-commands.sh FURROW_BINARY [HELP_DIR]
set -euo pipefail
bin=${1:?usage: furrow-commands.sh FURROW_BINARY [HELP_DIR]}
help_dir=${2:-}

# The "Subcommands:" section of CLI11's help: two-space indent, name, two or more spaces, text.
subcommands_of() {
  local text name
  text=$(exec -a furrow "$bin" "$@" --help)   # argv[0] "furrow": usage lines without a build path
  if [ -n "$help_dir" ]; then
    name=furrow${*:+-$*}
    printf '%s\n' "$text" > "$help_dir/${name// /-}.txt"
  fi
  printf '%s\n' "$text" | awk '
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
