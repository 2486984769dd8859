#!/usr/bin/env bash
# `cmake --install` into a DESTDIR, for the /usr and /usr/local prefixes: the
# executables in bin, the systemd unit in lib/systemd/system with ExecStart
# naming the installed seamd and its --config the installed default
# configuration (/etc/seamtrack for /usr, <prefix>/etc/seamtrack otherwise),
# the documentation the unit links to, the example configurations in share.
set -euo pipefail
BUILD="$1"
T=$(mktemp -d /tmp/seam-install.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

check_prefix() {
  local prefix="$1" etc="$2" root="$T/root$3"
  DESTDIR="$root" cmake --install "$BUILD" --prefix "$prefix" > "$T/install.log" 2>&1 \
    || { cat "$T/install.log"; fail "cmake --install --prefix $prefix failed"; }
  for exe in seamd seamctl seam-render seam-extract seam-calib up6-sim; do
    [ -x "$root$prefix/bin/$exe" ] || fail "$prefix: bin/$exe not installed"
  done
  # Only the product's programs (no test or guest programs).
  local extra; extra=$(ls "$root$prefix/bin" | grep -vxE 'seamd|seamctl|seam-render|seam-extract|seam-calib|up6-sim|seam-bench' || true)
  [ -z "$extra" ] || fail "$prefix: bin holds more than the tools: $extra"
  local unit="$root$prefix/lib/systemd/system/seamd.service"
  [ -f "$unit" ] || fail "$prefix: no unit in lib/systemd/system"
  grep -q '@' "$unit" && fail "$prefix: unit has unsubstituted @...@: $(grep '@' "$unit")"
  local exec_line; exec_line=$(grep '^ExecStart=' "$unit") || fail "$prefix: unit has no ExecStart"
  read -r -a words <<< "${exec_line#ExecStart=}"
  [ "${words[0]}" = "$prefix/bin/seamd" ] || fail "$prefix: ExecStart runs ${words[0]}, seamd is at $prefix/bin/seamd"
  [ -x "$root${words[0]}" ] || fail "$prefix: ExecStart's ${words[0]} is not in the tree"
  [ "${words[1]}" = "--config" ] || fail "$prefix: ExecStart does not pass --config"
  [ "${words[2]}" = "$etc/seamtrack/seamtrack.yaml" ] || fail "$prefix: --config ${words[2]}, expected $etc/seamtrack/seamtrack.yaml"
  [ -f "$root${words[2]}" ] || fail "$prefix: the configuration ${words[2]} is not installed"
  "$root${words[0]}" --check-config --config "$root${words[2]}" > /dev/null \
    || fail "$prefix: the installed configuration does not load"
  local doc; doc=$(sed -n 's|^Documentation=file://||p' "$unit")
  [ -f "$root$doc" ] || fail "$prefix: the unit's Documentation $doc is not installed"
  [ -f "$root$prefix/share/seamtrack/sim.yaml" ] || fail "$prefix: share/seamtrack/sim.yaml not installed"
  [ -f "$root$prefix/share/seamtrack/scenes/v_groove.yaml" ] || fail "$prefix: share/seamtrack/scenes not installed"
  # Nothing lands outside the prefix but the configuration.
  local stray; stray=$(cd "$root" && find . -type f | sed 's|^\.||' | grep -v "^$prefix/" | grep -v "^$etc/seamtrack/" || true)
  [ -z "$stray" ] || fail "$prefix: files outside $prefix and $etc/seamtrack: $stray"
  echo "prefix $prefix: $(cd "$root" && find . -type f | wc -l) files, ExecStart=${exec_line#ExecStart=}"
}

# Without --config, the built seamd reads the configuration under the configured prefix.
configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$BUILD/CMakeCache.txt")
if [ "$configured" = /usr ]; then want=/etc; else want=$configured/etc; fi
"$BUILD/bin/seamd" --help | grep -qF "$want/seamtrack/seamtrack.yaml" \
  || fail "seamd's default --config is not $want/seamtrack/seamtrack.yaml: $("$BUILD/bin/seamd" --help | grep -e --config)"

check_prefix /usr /etc usr
check_prefix /usr/local /usr/local/etc usrlocal
echo "1 passed, 0 failed"
