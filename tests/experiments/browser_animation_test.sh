#!/bin/sh
# The animated walk (biped animate RUN_DIR --out walk.html) in a real headless browser, Debian's
# chromium: the page loads and plays without a script error (its body's data-status is "ready",
# the time shown advances), it fits an 800 x 500 window with the planned posture on top and the axis
# labels apart, and screenshots at two times (#t=0.1, #t=0.6) differ. Exit 77 (ctest:
# skipped) only when chromium is not installed; scripts/install-deps.sh installs it, so CI runs this.
# usage: browser_animation_test.sh BIPED SCRATCH_DIR
set -eu
biped=$1
dir=$2
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "browser_animation_test: SKIPPED: chromium is not installed (apt-get install chromium; scripts/install-deps.sh)"
  exit 77
fi
rm -rf "$dir"
mkdir -p "$dir"
# A short run: the paper's scenario in single support for 0.7 s, on the fast closed-form plant.
"$biped" simulate --set mode=single-support --set duration=0.7 --set plant=closed-form --set record_every=4 \
  --controller ctc --out "$dir/run" --animate "$dir/walk.html"
"$biped" animate "$dir/run" --out "$dir/walk_animate.html"
cmp -s "$dir/walk.html" "$dir/walk_animate.html" || { echo "FAIL: biped animate and simulate --animate wrote different pages"; exit 1; }

run_browser() {
  # A profile of its own, so that concurrent runs do not share one; no network is needed.
  "$browser" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$dir/profile" \
    --virtual-time-budget=3000 "$@" 2>"$dir/chromium.log"
}

# Playing (#play=1) for the virtual time budget: loads, draws and advances without a script error.
dom=$(run_browser --dump-dom "file://$dir/walk.html#play=1")
status=$(printf '%s' "$dom" | grep -o 'data-status="[^"]*"' | head -n 1)
if [ "$status" != 'data-status="ready"' ]; then
  echo "FAIL: the page's status is ${status:-missing}, not data-status=\"ready\""
  printf '%s\n' "$dom" | grep -o 'id="readout"[^<]*' || true
  cat "$dir/chromium.log"
  exit 1
fi
shown=$(printf '%s' "$dom" | grep -o 't = [0-9.]* s' | head -n 1)
case "$shown" in
  "t = 0.000 s" | "") echo "FAIL: playing did not advance the time (${shown:-no time shown})"; exit 1 ;;
esac
# Each chromium start takes about 4 s here: one page load for the DOM, two for the screenshots.

# The layout at a small window (800 x 500): the page fits without scrolling, the planned posture
# is the drawing's top layer (over the actual one, so it shows where tracking is exact), the x
# axis' unit sits above the tick labels' row, and no tick label is anchored across the window's edge.
dom_small=$(run_browser --dump-dom --window-size=800,500 "file://$dir/walk.html#t=0.3")
printf '%s' "$dom_small" > "$dir/small.html"
/usr/bin/python3 - "$dir/small.html" <<'PY' || exit 1
import re, sys
page = open(sys.argv[1]).read()
fits = re.search(r'data-fits-window="([^"]*)"', page)
if not fits or fits.group(1) != "true":
    sys.exit(f"FAIL: at 800 x 500 the page does not fit the window (data-fits-window={fits.group(1) if fits else None})")
groups = re.findall(r"<g[^>]*>", page[page.index('<svg id="view"'):])
if 'id="planned"' not in groups[-1]:
    sys.exit("FAIL: the planned posture is not the drawing's top layer: " + groups[-1])
unit = re.search(r'<text[^>]*id="unit-x"[^>]*>', page).group(0)
ticks = re.findall(r'<text[^>]*class="tick-x"[^>]*>', page)
y = lambda tag: float(re.search(r' y="([^"]*)"', tag).group(1))
if not ticks or any(abs(y(unit) - y(t)) < 1e-9 for t in ticks):
    sys.exit("FAIL: the x axis' unit is on the tick labels' row")
x = lambda tag: float(re.search(r' x="([^"]*)"', tag).group(1))
anchors = [re.search(r'text-anchor="([^"]*)"', t).group(1) for t in ticks]
if anchors[0] == "end" or anchors[-1] == "start":
    sys.exit(f"FAIL: tick labels anchored across the window's edge: {anchors}")
print(f"browser_animation_test: fits 800 x 500, planned on top, {len(ticks)} x ticks anchored {anchors[0]} .. {anchors[-1]}")
PY

run_browser --screenshot="$dir/a.png" --window-size=800,600 "file://$dir/walk.html#t=0.1"
run_browser --screenshot="$dir/b.png" --window-size=800,600 "file://$dir/walk.html#t=0.6"
for f in a b; do
  [ -s "$dir/$f.png" ] || { echo "FAIL: no screenshot $dir/$f.png"; cat "$dir/chromium.log"; exit 1; }
done
if cmp -s "$dir/a.png" "$dir/b.png"; then
  echo "FAIL: the screenshots at t = 0.1 s and t = 0.6 s are the same"
  exit 1
fi
# Not only the time readout: the drawing below the controls differs (the robot moved).
if /usr/bin/python3 -c "import PIL" 2>/dev/null; then
  /usr/bin/python3 - "$dir/a.png" "$dir/b.png" <<'PY' || exit 1
import sys
from PIL import Image, ImageChops
a, b = (Image.open(p).convert("RGB") for p in sys.argv[1:3])
w, h = a.size
box = (0, int(0.2 * h), w, h)
diff = ImageChops.difference(a.crop(box), b.crop(box)).convert("L").point(lambda v: 255 if v > 40 else 0)
changed = sum(1 for v in diff.getdata() if v)
print(f"browser_animation_test: {changed} pixels of the drawing differ")
sys.exit(0 if changed > 200 else "FAIL: the drawings at t = 0.1 s and t = 0.6 s are (almost) the same")
PY
fi
echo "browser_animation_test: ok (ready; screenshots at 0.1 s and 0.6 s differ: $(wc -c <"$dir/a.png") and $(wc -c <"$dir/b.png") bytes)"
rm -rf "$dir"
