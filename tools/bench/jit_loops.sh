#!/bin/bash
# The machine code llvmpipe made of a render's shaders, and the size of its loops: a count
# that does not move with the machine's noise, for changes to the walk.
#
#   tools/bench/jit_loops.sh VOLRAY SCENE.json OUT_PREFIX
#
# Runs `VOLRAY render SCENE --repeat 3` under gdb (address randomisation off), stops at the
# second draw (the shaders are compiled by then), dumps every anonymous executable mapping
# (the JIT'd code) to OUT_PREFIX.N.bin, disassembles them to OUT_PREFIX.asm and prints the
# innermost loops: instructions, per-lane loads (vpinsrd: gathers llvmpipe could not make
# one load), divisions and calls (texture functions). Needs gdb and objdump (binutils);
# VOLRAY must keep its symbols (the build's default). `perf record -e cpu-clock` under
# `setarch -R` gives samples at the same addresses.
set -euo pipefail
[ $# -eq 3 ] || { sed -n 4,4p "$0"; exit 2; }
volray=$1 scene=$2 out=$3
for tool in gdb objdump python3; do
  command -v $tool >/dev/null || { echo "jit_loops.sh: $tool is missing (apt-get install gdb binutils)" >&2; exit 1; }
done
script=$(mktemp)
trap 'rm -f "$script"' EXIT
stop_at_second_draw="set pagination off
set confirm off
break volray::Raycaster::drawIntoTarget
ignore 1 1
run"
printf '%s\ninfo proc mappings\n' "$stop_at_second_draw" >"$script"
maps=$(timeout 300 gdb -q -batch -x "$script" --args "$volray" render "$scene" --repeat 3 -o "$out.png" 2>/dev/null |
  awk '$5 == "r-xp" && NF == 5 {print $1, $2}')
[ -n "$maps" ] || { echo "jit_loops.sh: no JIT code found (did the render reach a second draw?)" >&2; exit 1; }
dumps=$(n=0; while read -r lo hi; do echo "dump binary memory $out.$n.bin $lo $hi"; n=$((n + 1)); done <<<"$maps")
printf '%s\n%s\n' "$stop_at_second_draw" "$dumps" >"$script"
timeout 300 gdb -q -batch -x "$script" --args "$volray" render "$scene" --repeat 3 -o "$out.png" >/dev/null 2>&1
: >"$out.asm"
n=0
while read -r lo hi; do
  objdump -D -b binary -m i386:x86-64 --adjust-vma="$lo" "$out.$n.bin" >>"$out.asm"
  n=$((n + 1))
done <<<"$maps"
python3 - "$out.asm" <<'PY'
import collections, re, sys
ins = []
for line in open(sys.argv[1]):
    m = re.match(r'\s*([0-9a-f]+):\t[0-9a-f ]+\t(.*)', line)
    if m:
        ins.append((int(m.group(1), 16), m.group(2).strip()))
print("%d instructions, %d per-lane loads (vpinsrd)" %
      (len(ins), sum(t.startswith("vpinsrd") for _, t in ins)))
loops = set()
for a, t in ins:
    m = re.match(r'j\w+\s+0x([0-9a-f]+)$', t)
    if m and int(m.group(1), 16) < a:
        loops.add((int(m.group(1), 16), a))
rows = []
for lo, hi in loops:
    body = [t for a, t in ins if lo <= a <= hi]
    ops = collections.Counter(t.split()[0] for t in body)
    rows.append((len(body), lo, hi, ops))
print("innermost loops (instructions, per-lane loads, divisions, calls):")
for n, lo, hi, ops in sorted(rows)[:16]:
    print("  %x-%x: %4d, vpinsrd %3d, vdivps %2d, calls %d" %
          (lo, hi, n, ops["vpinsrd"], ops["vdivps"], ops["call"]))
PY
