# Sourced by the seamd --report tests (seamd_weld.sh, seamd_welding_scene.sh), after
# BIN and SRC are set: a scratch directory $T removed on exit, fail() with the tail
# of seamd's log, and report_config, which copies a shipped config with its scene
# paths pointing into the source tree and plain console output.
T=$(mktemp -d /tmp/seamd-report.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; tail -30 "$T/seamd.log" || true; exit 1; }
# report_config CONFIG OUT [sed -e expressions for the test's own changes...]
report_config() {
  local in=$1 out=$2
  shift 2
  sed -e "s#scene: scenes/#scene: $SRC/config/scenes/#" -e "s#sink: auto #sink: plain#" "$@" "$in" > "$out"
}
