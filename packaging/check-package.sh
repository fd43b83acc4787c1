#!/usr/bin/env bash
# CI check of the Debian package as a user gets it: builds the .deb with CPack from an existing
# build folder, checks it with lintian (no error allowed) and appstreamcli, unpacks it with
# `dpkg-deb -x` into a temporary folder and runs the unpacked binary: --version, docs/cli.md
# against its --help, a headless screenshot (checked not blank), every panel through
# docs/render-screenshots.sh (none blank, each with its guide page) and a mono calibration of
# opencv-doc's left01..left14.jpg.
# Any failure exits non-zero with a line saying what broke.
# Usage: packaging/check-package.sh [BUILD_DIR]   (default: build/ci, else build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
start=$SECONDS

fail() { echo "check-package: FAIL: $*" >&2; exit 1; }
step() { echo "check-package: [$((SECONDS - start)) s] $*"; }

for tool in help2man lintian appstreamcli dpkg-deb dpkg-shlibdeps groff /usr/bin/identify; do
  command -v "$tool" >/dev/null || fail "$tool is missing: run packaging/install-deps.sh"
done

build=${1:-}
if [ -z "$build" ]; then
  for d in build/ci build/release; do
    [ -f "$d/CPackConfig.cmake" ] && { build=$d; break; }
  done
fi
if [ -z "$build" ]; then
  build=build/release
  cmake --preset release -DFURROW_BUILD_TESTS=OFF >/dev/null
fi
[ -f "$build/CPackConfig.cmake" ] || fail "$build is not a configured build folder (no CPackConfig.cmake)"
# Reconfigure so a packaging change on this branch (install rules, CPack fields) is in force.
cmake "$build" >/dev/null
cmake --build "$build" --target furrow -j2 >/dev/null

step "building the package in $build"
cpack_log=$(cd "$build" && cpack -G DEB 2>&1) || { echo "$cpack_log" >&2; fail "cpack -G DEB failed in $build"; }
deb=$(sed -n 's/^CPack: - package: \(.*\.deb\) generated\.$/\1/p' <<< "$cpack_log" | tail -1)
[ -f "$deb" ] || { echo "$cpack_log" >&2; fail "cpack printed no package path"; }
step "package $deb ($(du -k "$deb" | cut -f1) KiB)"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- the package's metadata and files ------------------------------------------------------------
field() { dpkg-deb -f "$deb" "$1"; }
for f in Maintainer Homepage Description Recommends; do [ -n "$(field "$f")" ] || fail "control field $f is empty"; done
grep -qw opencv-doc <<< "$(field Recommends)" || fail "Recommends lacks opencv-doc (the demo's real images)"
[ "$(field Description | wc -l)" -ge 3 ] || fail "the Description has no extended part"

root=$tmp/root
dpkg-deb -x "$deb" "$root"
bin=$root/usr/bin/furrow
[ -x "$bin" ] || fail "usr/bin/furrow is not in the package"
for f in usr/share/doc/furrow/copyright usr/share/doc/furrow/changelog.Debian.gz \
         usr/share/applications/furrow.desktop usr/share/man/man1/furrow.1.gz; do
  [ -s "$root/$f" ] || fail "$f is missing from the package"
done
grep -q '^Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' \
  "$root/usr/share/doc/furrow/copyright" || fail "copyright is not machine-readable (DEP-5)"
if readelf -S "$bin" | grep -qE '\.symtab|\.debug_'; then fail "usr/bin/furrow is not stripped"; fi
if ldd "$bin" | grep -q 'not found'; then ldd "$bin" | grep 'not found' >&2; fail "unresolved shared libraries"; fi

# One man page per subcommand the binary itself lists, and each renders without a warning.
expected=$(( $("$src/packaging/furrow-commands.sh" "$bin" | wc -l) + 1 ))
pages=$(find "$root/usr/share/man/man1" -name 'furrow*.1.gz' | wc -l)
[ "$pages" -eq "$expected" ] || fail "$pages man pages for $expected commands"
for p in "$root"/usr/share/man/man1/*.1.gz; do
  warnings=$(zcat "$p" | groff -man -Tutf8 -ww -z 2>&1) || fail "groff cannot render $p"
  [ -z "$warnings" ] || { echo "$warnings" >&2; fail "groff warns on $(basename "$p")"; }
done
# `man furrow` finds the page where the package puts it (MANPATH stands in for the installed /usr/share/man).
MANPATH="$root/usr/share/man" man -w furrow >/dev/null 2>&1 || fail "man -w furrow finds no page in usr/share/man"
MANPATH="$root/usr/share/man" man -w furrow-calibrate-mono >/dev/null 2>&1 || fail "man -w furrow-calibrate-mono finds no page"
# F1 opens usr/share/doc/furrow/panels/<slug>.md: every panel the binary registers needs its page.
while IFS= read -r panel; do
  page=usr/share/doc/furrow/panels/$(tr '[:upper:] ' '[:lower:]-' <<< "$panel").md
  [ -s "$root/$page" ] || fail "panel '$panel' has no user-guide page $page in the package"
done < <("$bin" screenshot --list)
step "$pages man pages, a guide page per panel, copyright, changelog, desktop entry: present"
# The guide's CLI reference is the --help of this very binary (docs/cli.md cannot drift).
"$src/docs/make-cli-reference.sh" --check "$bin" >"$tmp/cli.txt" 2>&1 \
  || { tail -40 "$tmp/cli.txt" >&2; fail "docs/cli.md differs from the binary's --help: run docs/make-cli-reference.sh"; }
step "docs/cli.md matches the binary's --help"

metainfo=$(find "$root/usr/share/metainfo" -name '*.metainfo.xml' | head -1)
[ -n "$metainfo" ] || fail "no AppStream metainfo in usr/share/metainfo"
appstreamcli validate --no-net "$metainfo" >"$tmp/appstream.txt" 2>&1 || { cat "$tmp/appstream.txt" >&2; fail "appstreamcli validate"; }
step "appstreamcli validate: $(tail -1 "$tmp/appstream.txt")"

# lintian exits 2 on an error tag; warnings and infos are listed (packaging/README.md says why each is left).
lintian --fail-on error --display-info "$deb" >"$tmp/lintian.txt" 2>&1 || { cat "$tmp/lintian.txt" >&2; fail "lintian reports an error"; }
step "lintian: no error; $(grep -c '^W:' "$tmp/lintian.txt" || true) warning(s), $(grep -c '^I:' "$tmp/lintian.txt" || true) info(s)"
grep -E '^[EWI]:' "$tmp/lintian.txt" | sed 's/^/  /' || true

# --- the unpacked binary runs ----------------------------------------------------------------------
# A fresh user: no settings, no demo folder from an earlier run.
export HOME=$tmp/home XDG_CONFIG_HOME=$tmp/home/.config XDG_DATA_HOME=$tmp/home/.local/share
mkdir -p "$HOME"
want="furrow $(field Version | sed 's/-[^-]*$//')"
got=$("$bin" --version)
[ "$got" = "$want" ] || fail "--version printed '$got', the package is '$want'"
step "--version: $got"

data=/usr/share/doc/opencv-doc/examples/data
[ -f "$data/left01.jpg" ] || fail "opencv-doc is not installed ($data/left01.jpg): apt-get install opencv-doc"
# A one-dataset workspace of opencv-doc's left images: the Calibration panel detects and solves
# them before the capture (the demo workspace would also simulate its sets, which takes longer).
mkdir -p "$tmp/ws"
{
  printf '{"format": "furrow-workspace", "format_version": 1, "title": "package check", "results": [],\n'
  printf ' "datasets": [{"name": "opencv left camera", "kind": "image_set", "meta": {"board": "9x6", "square_size_m": 0.025},\n'
  printf '  "files": [%s]}]}\n' "$(printf '"%s",' "$data"/left[0-9][0-9].jpg | sed 's/,$//')"
} > "$tmp/ws/workspace.json"
shot=$tmp/calibration.png
"$bin" screenshot --panel Calibration --workspace "$tmp/ws" --out "$shot" --size 1024x640 >"$tmp/shot.txt" 2>&1 \
  || { cat "$tmp/shot.txt" >&2; fail "furrow screenshot --panel Calibration"; }
sd=$(/usr/bin/identify -format '%[fx:standard_deviation]' "$shot") || fail "cannot read the screenshot $shot"
awk -v s="$sd" 'BEGIN { exit !(s > 0.05) }' || fail "the screenshot is blank (standard deviation $sd <= 0.05)"
step "headless screenshot of the Calibration panel: 1024x640, standard deviation $sd"

# Every panel, as the user guide's screenshots are made: the one script that renders them, run on
# the unpacked binary into a scratch folder (docs/panels/images is left alone). It fails when a
# panel renders blank or has no page in docs/panels.
FURROW_DOCS_WORKSPACE=$tmp/docs-ws "$src/docs/render-screenshots.sh" "$bin" "$tmp/shots" >"$tmp/shots.txt" 2>&1 \
  || { cat "$tmp/shots.txt" >&2; fail "docs/render-screenshots.sh on the unpacked binary"; }
step "$(tail -1 "$tmp/shots.txt")"

"$bin" calibrate mono --board 9x6 --square 0.025 --out "$tmp/left.yaml" "$data"/left[0-9][0-9].jpg >"$tmp/calib.txt" 2>&1 \
  || { cat "$tmp/calib.txt" >&2; fail "furrow calibrate mono on opencv-doc's left images"; }
# OpenCV's own calibration of these 13 views gives fx about 535 px at about 0.34 px RMS.
rms=$(sed -n 's/^RMS \([0-9.]*\) px.*/\1/p' "$tmp/calib.txt")
fx=$(sed -n 's/^fx \([0-9.]*\) .*/\1/p' "$tmp/calib.txt")
grep -q '^13 of 13 boards found' "$tmp/calib.txt" || { cat "$tmp/calib.txt" >&2; fail "not all 13 boards found"; }
awk -v r="$rms" -v f="$fx" 'BEGIN { exit !(r > 0 && r < 0.5 && f > 525 && f < 545) }' \
  || { cat "$tmp/calib.txt" >&2; fail "calibration off: RMS '$rms' px, fx '$fx' px"; }
grep -q '^camera_matrix:' "$tmp/left.yaml" || fail "the calibration file has no camera_matrix"
step "calibrate mono: 13 of 13 boards, RMS $rms px, fx $fx px"

step "OK in $((SECONDS - start)) s"
