#!/usr/bin/env bash
# The rollout player (issue 14): `peglab render` writes one self-contained page (no
# network); refusals exit 2; in headless Chromium the page loads with no console error,
# its script runs, and the canvas differs between two scrub positions. The screenshots
# stay in OUT as test artefacts.
# Usage: render_test.sh PEGLAB EXAMPLE_PLUGIN OUT
set -u
peglab="$1"
example="$2"
out="$3"
rm -rf "$out"
mkdir -p "$out"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$peglab" render --out "$out/peg.html" >"$out/render.txt" 2>&1 || fail "peglab render: $(cat "$out/render.txt")"
grep -qF "player: $out/peg.html (3 engines" "$out/render.txt" || grep -qF "player: $out/peg.html (" "$out/render.txt" || fail "render did not name its page: $(cat "$out/render.txt")"
# self-contained: no address, no external script, style or image
grep -qiE 'https?://|<link|<img|src=' "$out/peg.html" && fail "the page refers to something outside itself: $(grep -oiE 'https?://[^"]*|<link[^>]*|<img[^>]*|src=[^ >]*' "$out/peg.html" | head -3)"
grep -qF 'getContext("2d")' "$out/peg.html" || fail "the page draws on no canvas"
for engine in $("$peglab" list | awk '/^backends:/{on=1;next} /^[a-z]/{on=0} on && !/not built/{print $1}'); do
  grep -qF "\"name\":\"$engine\"" "$out/peg.html" || fail "the page lacks the $engine episode"
done
# refusals before any work
"$peglab" render --out "$out" >/dev/null 2>"$out/err.txt"
[ $? = 2 ] && grep -qF "is a folder" "$out/err.txt" || fail "a folder as --out: $(cat "$out/err.txt")"
"$peglab" render --task no_such_task --out "$out/x.html" >/dev/null 2>"$out/err.txt"
[ $? = 2 ] && grep -qF "unknown task 'no_such_task'" "$out/err.txt" || fail "an unknown task: $(cat "$out/err.txt")"
[ -e "$out/x.html" ] && fail "a refused render left a page behind"
# a task with several bodies: the tracked box has its role
"$peglab" --plugin "$example" render --task pusher_box --backends box2d --out "$out/pusher.html" >/dev/null 2>&1 || fail "render pusher_box"
grep -qF '"name":"box","half_width":0.25,"half_height":0.25,"role":"tracked"' "$out/pusher.html" || fail "the tracked box is not marked"

# the animated GIF of the same episode (matplotlib with pillow), its JSON cleaned up
"$peglab" render --backends box2d --out "$out/small.html" --gif "$out/peg.gif" >"$out/gif.txt" 2>&1 || fail "render --gif: $(cat "$out/gif.txt")"
[ "$(head -c 6 "$out/peg.gif" 2>/dev/null)" = "GIF89a" ] || fail "render --gif wrote no GIF"
[ -e "$out/peg.gif.json" ] && fail "render --gif left its data file behind"
/usr/bin/python3 -c "import sys; from PIL import Image; sys.exit(0 if Image.open(sys.argv[1]).n_frames > 10 else 1)" "$out/peg.gif" ||
  fail "the GIF is not animated"

# the page in a real browser
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "SKIPPED: the browser check needs chromium (Debian: apt-get install chromium); the page itself was checked"
else
  shot() {  # step name
    timeout 120 "$browser" --headless --no-sandbox --disable-gpu --user-data-dir="$out/profile" \
      --enable-logging=stderr --v=0 --virtual-time-budget=3000 --window-size=1350,560 \
      --screenshot="$out/$2.png" "file://$out/peg.html#step=$1" >"$out/$2.log" 2>&1 ||
      fail "chromium on step $1: $(tail -5 "$out/$2.log")"
    grep -qF '"peglab-player ready:' "$out/$2.log" || fail "step $1: the page's script did not run: $(grep CONSOLE "$out/$2.log")"
    # Chromium logs every console message (errors, warnings, uncaught exceptions) as
    # CONSOLE: the page's own ready line must be the only one
    grep -F 'CONSOLE' "$out/$2.log" | grep -vF '"peglab-player ready:' >"$out/$2.console"
    [ -s "$out/$2.console" ] && fail "step $1: console messages: $(cat "$out/$2.console")"
    [ "$(stat -c %s "$out/$2.png" 2>/dev/null || echo 0)" -gt 5000 ] || fail "step $1: no screenshot"
  }
  shot 0 start
  shot 150 middle
  cmp -s "$out/start.png" "$out/middle.png" && fail "the canvas is the same at steps 0 and 150"
  echo "screenshots: $out/start.png $out/middle.png"
fi

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "render tests passed"
