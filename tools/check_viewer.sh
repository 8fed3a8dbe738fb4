#!/usr/bin/env bash
# Renders armkit's offline 3D viewer in headless Chromium and checks that it draws something and
# raises no script error. Not part of `cargo test` (CI may lack Chromium).
#
#   tools/check_viewer.sh [viewer.html]     # default: builds one with `armkit view`
#
# Writes target/check_viewer/{viewer.html,out.png,dom.html,chromium.log}.
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/check_viewer
mkdir -p "$out"

if ! command -v chromium >/dev/null; then
    apt-get update && apt-get install -y chromium
fi

if [[ $# -ge 1 ]]; then
    html=$(realpath "$1")
else
    cat >"$out/path.json" <<'EOF'
{"path": [[0, -1.2, 1.4, -0.3, 1.2, 0], [0.6, -0.9, 1.0, -0.6, 1.0, 0.8], [1.2, -1.3, 0.4, -0.1, 0.6, 1.6]]}
EOF
    cat >"$out/scene.json" <<'EOF'
{"box": [{"name": "table", "half_extents": [0.5, 0.4, 0.02], "position": [0.45, 0.1, -0.03],
          "orientation_quat_xyzw": [0, 0, 0, 1]}],
 "cylinder": [{"name": "post", "radius": 0.05, "length": 0.4, "position": [0.3, 0.45, 0.2],
               "orientation_quat_xyzw": [0, 0, 0, 1]}],
 "sphere": [{"name": "ball", "radius": 0.08, "position": [0.5, -0.3, 0.45]}]}
EOF
    cargo run --quiet -p armkit-cli -- view --robot ur5e --path "$out/path.json" \
        --scene "$out/scene.json" -o "$out/viewer.html" >/dev/null
    html=$(realpath "$out/viewer.html")
fi

chrome() {
    chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --enable-unsafe-swiftshader --user-data-dir="$(mktemp -d)" \
        --window-size=1200,800 --virtual-time-budget=3000 "$@" "file://$html"
}

chrome --screenshot="$out/out.png" --enable-logging=stderr --v=0 2>"$out/chromium.log" || true
chrome --dump-dom 2>/dev/null >"$out/dom.html"

status=$(grep -o 'data-status="[^"]*"' "$out/dom.html" | head -1 || true)
echo "page status: ${status:-none}"
if grep -E "Uncaught|ERROR:CONSOLE" "$out/chromium.log"; then
    echo "console errors (see $out/chromium.log)" >&2
    exit 1
fi
[[ "$status" == 'data-status="ok"' ]] || { echo "viewer did not start" >&2; exit 1; }
python3 tools/check_screenshot.py "$out/out.png"
echo "screenshot: $out/out.png"
