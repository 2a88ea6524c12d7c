#!/usr/bin/env bash
# Renders a rally report.html in a real browser (headless Chromium, Debian's `chromium` package)
# and checks that the result is a real rendering:
#
#   - the screenshot PNG exists, has the window's size and is not one flat colour;
#   - the DOM Chromium built (--dump-dom) has the page's title and every <img> of the file
#     (matched by its alt text), each with an embedded data: source.
#
# Usage: scripts/report-in-browser.sh REPORT.html [OUT.png]
#   OUT.png defaults to REPORT.png beside the page. WINDOW=WIDTHxHEIGHT sets the window
#   (default 1200x2000).
#
# Installs chromium with apt-get when it is missing (as root, or through sudo). Exit 0 when every
# check holds, 1 when one fails, 77 when no browser can be had here (not root and no sudo, no
# apt-get, or the install fails) so that a caller can tell "skipped" from "failed".
set -euo pipefail

fail() { echo "report-in-browser: FAILED: $*" >&2; exit 1; }
skip() { echo "report-in-browser: SKIPPED: $* (the page was not rendered)"; exit 77; }

[ $# -ge 1 ] || { echo "usage: $0 REPORT.html [OUT.png]" >&2; exit 2; }
PAGE=$(realpath "$1")
[ -f "$PAGE" ] || fail "no page at $1"
OUT=${2:-${PAGE%.html}.png}
WINDOW=${WINDOW:-1200x2000}
W=${WINDOW%x*}
H=${WINDOW#*x}

BROWSER=""
for b in chromium chromium-browser; do
  if command -v "$b" >/dev/null; then BROWSER=$b; break; fi
done
if [ -z "$BROWSER" ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null && sudo -n true 2>/dev/null || skip "chromium is missing, and neither root nor sudo to install it"
    SUDO="sudo -n"
  fi
  command -v apt-get >/dev/null || skip "chromium is missing and there is no apt-get to install it"
  echo "report-in-browser: installing chromium (Debian package)"
  if ! { $SUDO apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends chromium >/dev/null; }; then
    skip "apt-get could not install chromium"
  fi
  command -v chromium >/dev/null || skip "chromium installed but not on PATH"
  BROWSER=chromium
fi

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
# A profile of its own; no GPU, no sandbox (root in a container), no network is needed: the
# page holds everything it shows.
FLAGS=(--headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$WORK/profile"
  --no-first-run --no-default-browser-check --disable-extensions --window-size="$W,$H")
URL="file://$PAGE"

rm -f "$OUT"
timeout 120 "$BROWSER" "${FLAGS[@]}" --screenshot="$OUT" "$URL" >"$WORK/shot.log" 2>&1 ||
  { cat "$WORK/shot.log" >&2; fail "chromium did not take the screenshot"; }
[ -s "$OUT" ] || { cat "$WORK/shot.log" >&2; fail "chromium wrote no screenshot at $OUT"; }
timeout 120 "$BROWSER" "${FLAGS[@]}" --dump-dom "$URL" >"$WORK/dom.html" 2>"$WORK/dom.log" ||
  { cat "$WORK/dom.log" >&2; fail "chromium did not dump the DOM"; }

python3 - "$PAGE" "$WORK/dom.html" "$OUT" "$W" "$H" <<'EOF'
import html.parser, struct, sys, zlib

page_path, dom_path, png_path, want_w, want_h = sys.argv[1:6]

class Scan(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.title, self.in_title, self.imgs = "", False, []
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "title":
            self.in_title = True
        elif tag == "img":
            self.imgs.append((a.get("alt", ""), (a.get("src") or "")[:32]))
    def handle_endtag(self, tag):
        if tag == "title":
            self.in_title = False
    def handle_data(self, data):
        if self.in_title:
            self.title += data

def scan(path):
    s = Scan()
    s.feed(open(path, encoding="utf-8").read())
    return s

page, dom = scan(page_path), scan(dom_path)
problems = []
if not page.title.strip():
    problems.append("the page has no title")
if dom.title != page.title:
    problems.append(f"title in the browser {dom.title!r}, in the file {page.title!r}")
for alt, src in page.imgs:
    if (alt, src) not in dom.imgs:
        problems.append(f"<img alt={alt!r}> is not in the browser's DOM")
    if not src.startswith("data:image/"):
        problems.append(f"<img alt={alt!r}> is not embedded (src {src!r})")

def decode_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = ihdr
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        raise ValueError(f"unsupported PNG (depth {depth}, colour type {colour}, interlace {interlace})")
    raw, stride, bpp = zlib.decompress(idat), w * channels, channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(h):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, channels, rows

try:
    w, h, ch, rows = decode_png(png_path)
    if (w, h) != (int(want_w), int(want_h)):
        problems.append(f"screenshot is {w}x{h}, the window {want_w}x{want_h}")
    counts = {}
    for r in rows[::4]:
        for x in range(0, len(r), ch * 4):
            px = r[x:x + ch]
            counts[px] = counts.get(px, 0) + 1
    total = sum(counts.values())
    top = max(counts.values())
    if len(counts) < 16 or top > 0.995 * total:
        problems.append(f"screenshot is (nearly) one flat colour: {len(counts)} colours, the commonest {top / total:.1%}")
except Exception as e:
    problems.append(f"screenshot {png_path} does not decode: {e}")

if problems:
    for p in problems:
        print("report-in-browser:", p, file=sys.stderr)
    sys.exit(1)
print(f"report-in-browser: {page_path} rendered in Chromium: title {page.title!r}, "
      f"{len(page.imgs)} images in the DOM, screenshot {png_path} {w}x{h} with {len(counts)} colours")
EOF
