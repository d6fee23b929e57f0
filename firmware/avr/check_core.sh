#!/usr/bin/env bash
# Compile all of firmware/core for the ATmega2560 (avr-g++ 5.4, -std=gnu++14 -Os) and fail on:
#   - a header outside the C subset avr-libc provides (any C++ standard header, Arduino.h, avr/*),
#   - any reference to the heap or the C++ runtime library (malloc, free, new, delete, __cxa_*, std::),
#   - a file that does not compile.
# Usage: firmware/avr/check_core.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
src="${ROVER_CORE_SRC:-$root/firmware/core/src}"
out="${1:-$root/build/avr-core}"
mkdir -p "$out"

CXX="${AVR_CXX:-avr-g++}"
if ! command -v "$CXX" > /dev/null; then
  echo "check_core: $CXX not found (install gcc-avr avr-libc binutils-avr)" >&2
  exit 2
fi
FLAGS=(-std=gnu++14 -Os -mmcu=atmega2560 -DF_CPU=16000000L -fno-exceptions -fno-rtti
       -ffunction-sections -fdata-sections -Wall -Wextra -I"$src")
status=0

# 1. Includes: only the C headers of ARCHITECTURE.md and the core itself.
allowed='^(stdint|math|string|stddef|float|stdbool)\.h$'
while IFS= read -r line; do
  header="$(sed -E 's/.*#[[:space:]]*include[[:space:]]*<([^>]+)>.*/\1/' <<< "${line#*:*:}")"
  if ! [[ "$header" =~ $allowed ]]; then
    echo "check_core: forbidden header <$header>: ${line%%:*}:$(cut -d: -f2 <<< "$line")" >&2
    status=1
  fi
done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<' "$src" || true)

# 2. Compile every source, and one unit that includes every header (header-only modules too).
mapfile -t sources < <(find "$src" -name '*.cpp' | sort)
all_headers="$out/all_headers.cpp"
find "$src" -name '*.h' | sort | sed -E "s|^$src/(.*)$|#include \"\1\"|" > "$all_headers"
objects=()
for f in "${sources[@]}" "$all_headers"; do
  rel="${f#"$root"/}"
  obj="$out/$(echo "$rel" | tr '/' '_').o"
  if ! "$CXX" "${FLAGS[@]}" -c "$f" -o "$obj" 2> "$obj.log"; then
    echo "check_core: $rel does not compile for the AVR:" >&2
    cat "$obj.log" >&2
    status=1
    continue
  fi
  if [ -s "$obj.log" ]; then
    echo "check_core: warnings in $rel:" >&2
    cat "$obj.log" >&2
  fi
  objects+=("$obj")
done

# 3. No heap, no C++ runtime: undefined references in any object.
forbidden='^(malloc|free|calloc|realloc|_Znw.*|_Zna.*|_Zdl.*|_Zda.*|__cxa_.*|_ZSt.*|__gxx_personality.*)$'
for obj in "${objects[@]}"; do
  while read -r sym; do
    if [[ "$sym" =~ $forbidden ]]; then
      echo "check_core: $(basename "$obj" .o) references $sym (heap or C++ library)" >&2
      status=1
    fi
  done < <(avr-nm -u "$obj" | awk '{print $NF}')
done

if [ ${#objects[@]} -gt 0 ]; then
  rm -f "$out/libcore.a"
  avr-ar rcs "$out/libcore.a" "${objects[@]}"
  text=$(avr-size -t "$out/libcore.a" | tail -1 | awk '{print $1}')
  data=$(avr-size -t "$out/libcore.a" | tail -1 | awk '{print $2 + $3}')
  echo "check_core: ${#sources[@]} sources + all headers compiled for atmega2560: text ${text} B, data+bss ${data} B (before linking and garbage collection)"
fi
if [ $status -ne 0 ]; then
  echo "check_core: FAILED" >&2
fi
exit $status
