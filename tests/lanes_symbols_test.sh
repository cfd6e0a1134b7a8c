#!/usr/bin/env bash
# The wider translation units of the lane path and of the nearest index's key kernel (built with
# -mavx2 / -mavx512f) must define nothing but their entry points: an inline or template function
# they emitted as a weak symbol could be the copy the linker keeps for the whole program, and then
# run AVX instructions on a CPU without them.
# Usage: lanes_symbols_test.sh LIBRARY.a... (the collision and nearest rooms' libraries)
set -euo pipefail
libs=("$@")
status=0
# check MEMBER ISA WANT: MEMBER (an object of one of the libraries) defines exactly WANT ("T symbol" lines, any order).
check() {
  local member=$1 isa=$2 want=$3 syms
  syms=$(nm -A -g --defined-only "${libs[@]}" 2>/dev/null | awk -v m="$member" -F: '$2 == m {print $3}' | awk '{print $2, $3}' | sort)
  want=$(printf '%s\n' "$want" | sort)
  if [[ -z $syms ]]; then
    [[ $isa == sse2 ]] && { echo "FAIL: $member not found in ${libs[*]}"; status=1; }
    return 0  # the wide units exist on x86-64 builds only
  fi
  if [[ $syms != "$want" ]]; then
    echo "FAIL: $member defines more than its entry points:"
    echo "$syms" | sed 's/^/  /'
    status=1
  else
    echo "ok: $member defines only $(echo "$want" | cut -d' ' -f2 | tr '\n' ' ')"
  fi
}
for isa in sse2 avx2 avx512; do
  n=$( [[ $isa == avx512 ]] && echo 10 || echo 8 )  # the length of all_$isa
  check "collision_lanes_$isa.cpp.o" "$isa" \
    "T _ZN2qs5lanes${n}all_${isa}ERKNS0_5ModelERKNS0_5QueryEPh
T _ZN2qs5lanes$((n + 2))first_${isa}ERKNS0_5ModelERKNS0_5QueryE"
done
for isa in sse2 avx2; do
  check "nearest_keys_$isa.cpp.o" "$isa" "T _ZN2qs12nearest_keys9keys_${isa}EPKfjmS2_PfPj"
done
exit $status
