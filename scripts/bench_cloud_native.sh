#!/usr/bin/env bash
# The 3D view's WebGPU point drawing (web/src/cloud_view/point_raster.rs, the app's own code) natively on
# Vulkan (issue 21: 2 M points at 60 FPS or more on a GPU): frame time and FPS at 19 200 / 307 200 /
# 2 000 000 points on 640x480 and 1920x1080 targets (web/benches/point_raster.rs). Uses the machine's Vulkan
# driver where one is installed (the GPU's); without one, the SwiftShader that Debian's Chromium carries, a
# CPU figure comparable with scripts/bench_cloud_view.sh's. Needs the Vulkan loader (Debian: libvulkan1).
#
# Usage: scripts/bench_cloud_native.sh
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

swiftshader=/usr/lib/chromium/vk_swiftshader_icd.json
if [ -z "${VK_ICD_FILENAMES:-}" ] && ! ls /usr/share/vulkan/icd.d/*.json /etc/vulkan/icd.d/*.json >/dev/null 2>&1; then
  [ -f "$swiftshader" ] || { echo "no Vulkan driver and no $swiftshader (apt install chromium)" >&2; exit 1; }
  echo "no Vulkan driver installed: SwiftShader (CPU) from Chromium"
  export VK_ICD_FILENAMES="$swiftshader"
fi
# Build first, so the compiler does not share the cores with the timing.
cargo bench -p cobotsense-web --features native-gpu --bench point_raster --no-run --quiet
cargo bench -p cobotsense-web --features native-gpu --bench point_raster --quiet
