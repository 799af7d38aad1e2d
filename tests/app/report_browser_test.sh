#!/bin/sh
# The report opens in a real browser: make a short run, `stride report` it, render index.html
# from file:// in Debian's headless chromium (no server, no network) and check, in the DOM the
# browser dumps after the page's own script ran, that every <img> loaded (complete, naturalWidth
# > 0: data-loaded="yes") and that their number equals the number of figures.
# usage: report_browser_test.sh STRIDE_EXE [SCREENSHOT.png]
# Exit 77 (ctest: skipped) without /usr/bin/chromium or without python3-matplotlib.
set -eu
stride=$1
screenshot=${2:-}
chromium=/usr/bin/chromium

if [ ! -x "$chromium" ]; then
  echo "SKIP: $chromium not found (Debian package chromium)"
  exit 77
fi
if ! /usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "SKIP: /usr/bin/python3 cannot import matplotlib (Debian packages python3-matplotlib python3-numpy)"
  exit 77
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() {
  echo "FAIL: $*"
  exit 1
}

# Headless chromium on a file:// page, everything that could reach the network switched off.
browse() {
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --user-data-dir="$work/profile" \
    --virtual-time-budget=5000 "$@" 2>>"$work/chromium.log"
}

"$stride" sim rigid_walk --duration 4 --out "$work/run" >/dev/null || fail "stride sim"
"$stride" report "$work/run" || fail "stride report"
page="$work/run/report/index.html"
[ -f "$page" ] || fail "no $page"

figures=$(grep -o '<figure' "$page" | wc -l)
[ "$figures" -ge 4 ] || fail "index.html has $figures figures, expected at least 4"

browse --dump-dom "file://$page" >"$work/dom.html" || fail "chromium --dump-dom (log: $(tail -3 "$work/chromium.log"))"
loaded=$(grep -o 'data-loaded="yes"' "$work/dom.html" | wc -l)
broken=$(grep -o 'data-loaded="no"' "$work/dom.html" | wc -l)
grep -q "figures loaded: $figures/$figures" "$work/dom.html" ||
  fail "status line is not 'figures loaded: $figures/$figures': $(grep -o 'figures loaded: [0-9]*/[0-9]*' "$work/dom.html" || echo 'script did not run')"
[ "$loaded" -eq "$figures" ] || fail "$loaded of $figures images loaded ($broken broken)"
[ "$broken" -eq 0 ] || fail "$broken images did not load"

if [ -n "$screenshot" ]; then
  browse --hide-scrollbars --window-size=1100,2400 --screenshot="$screenshot" "file://$page" >/dev/null ||
    fail "chromium --screenshot"
  echo "screenshot: $screenshot"
fi
echo "PASS: $loaded/$figures figures loaded in chromium"
