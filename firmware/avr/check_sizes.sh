#!/usr/bin/env bash
# Size budgets of the two boards (issue 4): flash <= 50 % of the ATmega2560's application flash
# (253952 B without the 8 KB bootloader: 126976 B) and static RAM (.data + .bss + .noinit) <= 50 %
# of its 8 KB (4096 B); the rest of the RAM is the stack. Builds first (incremental), prints both
# figures per board, and on a RAM overrun the largest RAM symbols (avr-nm --size-sort -S).
# Usage: firmware/avr/check_sizes.sh [BUILD_DIR]     (exit 1 when a board is over budget)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/avr}"
flash_limit=126976
ram_limit=4096

if ! command -v avr-gcc > /dev/null; then
  echo "check_sizes: avr-gcc not found (install gcc-avr avr-libc binutils-avr arduino-core-avr)" >&2
  exit 2
fi
mkdir -p "$build"
make -s -C "$root/firmware/avr" BUILD="$build" all > "$build/check_sizes.log" 2>&1 || { cat "$build/check_sizes.log" >&2; exit 2; }

status=0
for board in sensor_board motor_board; do
  elf="$build/$board.elf"
  # avr-size -A: one line per section, "name size address".
  read -r text data bss noinit < <(avr-size -A "$elf" | awk '
    $1 == ".text" {t = $2} $1 == ".data" {d = $2} $1 == ".bss" {b = $2} $1 == ".noinit" {n = $2}
    END {print t + 0, d + 0, b + 0, n + 0}')
  flash=$((text + data))
  ram=$((data + bss + noinit))
  verdict=ok
  if [ "$flash" -gt "$flash_limit" ] || [ "$ram" -gt "$ram_limit" ]; then verdict=OVER; status=1; fi
  printf '%-12s flash %6d B (limit %d)   static RAM %5d B (limit %d; data %d + bss %d)   %s\n' \
    "$board" "$flash" "$flash_limit" "$ram" "$ram_limit" "$data" "$((bss + noinit))" "$verdict"
  if [ "$ram" -gt "$ram_limit" ]; then
    echo "  largest RAM symbols of $board (bytes, symbol):"
    # LTO renames file-local objects to NAME.lto_priv.N: strip that so c++filt can demangle them.
    avr-nm --size-sort -S "$elf" | awk 'tolower($3) ~ /^[bdv]$/ {
        size = 0; hex = toupper($2)
        for (i = 1; i <= length(hex); i++) size = size * 16 + index("0123456789ABCDEF", substr(hex, i, 1)) - 1
        sub(/\.lto_priv\.[0-9]+$/, "", $4); printf "%d %s\n", size, $4 }' | sort -rn | head -12 |
      while read -r size sym; do printf '    %5d  %s\n' "$size" "$(avr-c++filt "$sym")"; done
    named=$(avr-nm -S "$elf" | awk 'tolower($3) == "d" {
        size = 0; hex = toupper($2)
        for (i = 1; i <= length(hex); i++) size = size * 16 + index("0123456789ABCDEF", substr(hex, i, 1)) - 1
        total += size } END {print total + 0}')
    echo "    $((data - named)) B of .data without a symbol: string literals and constant images" \
         "(switch tables, default Params) copied to RAM at boot"
  fi
done
if [ $status -ne 0 ]; then
  echo "check_sizes: FAILED (a board is over its budget)" >&2
fi
exit $status
