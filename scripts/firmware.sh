#!/usr/bin/env bash
# Compiles the Arduino sketches in firmware/ for an Arduino Uno with Debian's arduino-mk (the HC-SR04
# pair in both wirings, the TOF board), fails on any warning or error in the sketches' own files, and
# prints each program's flash and RAM use. The line formatting they share with the protocol is tested
# on the host by bridge/tests/firmware.rs.
set -euo pipefail
cd "$(dirname "$0")/../firmware"
[ -f /usr/share/arduino/Arduino.mk ] || { echo "firmware: arduino-mk is missing: run scripts/setup.sh test" >&2; exit 1; }

build() {  # build SKETCH_DIR [MAKE_VARS...]
  local dir=$1; shift
  local log
  log=$(mktemp)
  if ! make -C "$dir" -s "$@" >"$log" 2>&1; then
    cat "$log" >&2; echo "firmware: $dir $* does not compile" >&2; exit 1
  fi
  # The Arduino core's own warnings are not ours; the sketch's and its headers' are.
  if grep -E "^(\./)?[a-z_]+\.(ino|h):[0-9]+:[0-9]+: (warning|error)" "$log" >&2; then
    echo "firmware: $dir $* compiles with warnings" >&2; exit 1
  fi
  rm -f "$log"
  local objdir=build-uno
  [ "${1:-}" = BISTATIC=1 ] && objdir=build-uno-bistatic
  local elf
  elf=$(ls "$dir/$objdir"/*.elf)
  # text+data go to flash (32 KiB on the Uno, 0.5 KiB bootloader), data+bss to RAM (2 KiB).
  avr-size "$elf" | awk -v name="$dir $*" 'NR == 2 {
    flash = $1 + $2; ram = $2 + $3;
    printf "firmware: %-24s flash %5d B of 32256, RAM %4d B of 2048\n", name, flash, ram;
    if (flash > 32256 || ram > 1536) { print "firmware: too big for an Uno" > "/dev/stderr"; exit 1 }
  }'
}

build hcsr04_pair
build hcsr04_pair BISTATIC=1
build tof_board
