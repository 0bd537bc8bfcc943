#!/usr/bin/env bash
# Feeds trayseg the bad inputs of docs/bad_inputs.md and prints the table's
# rows (input | exit code | first line of the message). Usage:
#   bash tests/fuzz/bad_inputs.sh [path/to/trayseg] > rows.md
set -uo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$(realpath "${1:-$here/build/trayseg}")"
w="$(mktemp -d /tmp/trayseg_bad_inputs.XXXXXX)"
trap 'rm -rf "$w"' EXIT
stripes="$here/scenarios/stripes.toml"
base=$'[run]\nduration = 1.0\n[species.big]\narea_fraction = 0.30\n[species.small]\narea_fraction = 0.34\n'
short=(--set species.big.count=40 --set species.small.count=90 --set run.dt=2e-5 --set run.duration=2
       --threads 1 --no-progress)

# row DESCRIPTION -- ARGS...: runs trayseg ARGS, prints a table row.
row() {
  local what="$1"; shift; shift
  local err rc t0=$SECONDS
  err="$(cd "$w" && timeout 120 "$bin" "$@" 2>&1 >/dev/null)"; rc=$?
  echo "$((SECONDS - t0)) s: $what" >&2
  err="$(printf '%s' "$err" | grep -v '^warning:' | grep -v '^ *$' | head -n 3 | sed "s#$w/##g; s#$here/##g" |
         tr '\n' ' ' | sed 's/|/\\|/g; s/ *$//')"
  printf '| %s | %s | %s |\n' "$what" "$rc" "$err"
}
toml() { printf '%s' "$2" > "$w/$1"; }
dump_head=$'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 40\n0 20\n-0.5 0.5\nITEM: ATOMS id type radius x y vx vy\n'
file_scenario() { printf '[run]\nduration = 1.0\n[init]\nkind = "file"\nfile = "%s"\n' "$w/$1" > "$w/$2"; }

echo "| input | exit | message |"
echo "|---|---|---|"
# Scenario files and --set.
toml k.toml "$base"$'[tray]\nLz = 3.0\n';           row "unknown key \`tray.Lz\`" -- run k.toml --out o
toml t.toml "$base"$'[trays]\nLx = 3.0\n';          row "unknown table \`[trays]\`" -- run t.toml --out o
toml ty.toml "$base";                                row "wrong type: \`--set run.dt=fast\`" -- run ty.toml --set run.dt=fast --out o
toml wt.toml $'[run]\nduration = "long"\n';         row "wrong type in a file: \`duration = \"long\"\`" -- run wt.toml --out o
toml tb.toml $'tray = 5\n';                          row "a value where a table belongs: \`tray = 5\`" -- run tb.toml --out o
row "negative time step \`--set run.dt=-1e-6\`" -- run ty.toml --set run.dt=-1e-6 --out o
row "time step above the contact's stability limit \`--set run.dt=1e-3\`" -- run ty.toml --set run.dt=1e-3 --out o
row "time step far above it \`--set run.dt=1e3\` (blames run.dt, not run.duration)" -- run ty.toml --set run.dt=1e3 --out o
row "time step \`--set run.dt=1e-300\` (1e300 steps)" -- run ty.toml --set run.dt=1e-300 --out o
row "time step \`--set run.dt=1e-12\` on the 100 s stripes run (1e14 steps)" -- run "$stripes" --set run.dt=1e-12 --out o
row "a drive period below the step \`--set tray.frequency=1e9\`" -- run ty.toml --set tray.frequency=1e9 --out o
row "Box2D step of 1 s \`--set run.backend=box2d --set box2d.dt=1\` (blames box2d.dt, not run.dump_interval)" -- run ty.toml --set run.backend=box2d --set box2d.dt=1 --out o
row "dump interval of 1e300 s (1e305 steps)" -- run ty.toml --set run.dump_interval=1e300 --out o
row "a tray of 9.9e10 discs \`--set tray.Lx=400000 --set tray.Ly=200000\`" -- run "$stripes" --set tray.Lx=400000 --set tray.Ly=200000 --out o
row "restitution out of range \`--set contact.restitution=1.5\`" -- run ty.toml --set contact.restitution=1.5 --out o
row "seed not an integer \`--set run.seed=1.5\`" -- run ty.toml --set run.seed=1.5 --out o
row "unknown backend \`--set run.backend=lammps\`" -- run ty.toml --set run.backend=lammps --out o
row "total area fraction 0.9 (unpackable)" -- run ty.toml --set species.big.area_fraction=0.56 --out o
row "infinite value \`--set tray.Lx=inf\`" -- run ty.toml --set tray.Lx=inf --out o
row "NaN value \`--set tray.Ly=nan\`" -- run ty.toml --set tray.Ly=nan --out o
row "huge integer \`--set species.big.count=99999999999999999999\`" -- run ty.toml --set species.big.count=99999999999999999999 --out o
row "negative checkpoint interval \`--set checkpoint.interval=-1\`" -- run ty.toml --set checkpoint.interval=-1 --out o
row "\`--set\` without \`=\`" -- run ty.toml --set run.dt --out o
row "\`--set\` of an unknown key" -- run ty.toml --set run.dtt=1 --out o
toml syn.toml $'[run\nduration = 1\n';              row "TOML syntax error" -- run syn.toml --out o
head -c 300 /dev/urandom > "$w/bin.toml";            row "300 random bytes as scenario file" -- run bin.toml --out o
printf '\xff\xfe[run]\n' > "$w/utf.toml";            row "invalid UTF-8" -- run utf.toml --out o
row "missing scenario file" -- run missing.toml --out o
row "a folder as scenario file" -- run . --out o
# Initial states from a dump (init.file).
file_scenario nodump f1.toml;                        row "init.file does not exist" -- run f1.toml --out o
cp "$stripes" "$w/notdump"; file_scenario notdump f2.toml; row "init.file is not a dump (a TOML file)" -- run f2.toml --out o
printf 'ITEM: TIMESTEP\nabc\n' > "$w/d3"; file_scenario d3 f3.toml; row "dump: TIMESTEP not a number" -- run f3.toml --out o
printf '%s1 1 0.5 10 10 0 0\n' "$dump_head" > "$w/d4"; file_scenario d4 f4.toml; row "dump: fewer atoms than announced" -- run f4.toml --out o
printf '%s1 1 0.5 10 10 0 0\n2 3 0.35 20 5 0 0\n' "$dump_head" > "$w/d5"; file_scenario d5 f5.toml; row "dump: atom type 3" -- run f5.toml --out o
printf '%s1 1 0.5 nan 10 0 0\n2 2 0.35 20 5 0 0\n' "$dump_head" > "$w/d6"; file_scenario d6 f6.toml; row "dump: NaN position" -- run f6.toml --out o
printf '%s1 1 0.5 10 10 1e300 0\n2 2 0.35 20 5 0 0\n' "$dump_head" > "$w/d7"; file_scenario d7 f7.toml; row "dump: speed 1e300 cm/s" -- run f7.toml --out o
printf '%s1 1 0.5 10 25 0 0\n2 2 0.35 20 5 0 0\n' "$dump_head" > "$w/d8"; file_scenario d8 f8.toml; row "dump: disc beyond the wall (y = 25)" -- run f8.toml --out o
printf '%s1 1 0.5 10 10 0 0\n2 2 0.35 10.2 10 0 0\n' "$dump_head" > "$w/d9"; file_scenario d9 f9.toml; row "dump: two discs overlapping by 0.93 D" -- run f9.toml --out o
sed 's/^0 40$/0 80/' "$w/d8" > "$w/d10"; file_scenario d10 f10.toml; row "dump: another tray size than the scenario's" -- run f10.toml --out o
printf '%s' "$dump_head" | sed 's/^2$/99999999/' > "$w/d11"; printf '1 1 0.5 10 10 0 0\n' >> "$w/d11"
file_scenario d11 f11.toml
# (capped at 2 GB of address space: without the cap it takes ~4.3 GB and ~45 s before the refusal)
(ulimit -v 2000000; row "dump: announces 99999999 atoms, holds 1 (address space capped at 2 GB)" -- run f11.toml --out o)
printf '%s1 1 0.5 10 10 0 0\n2 2 0.35 20 5 0 0\n' "$dump_head" > "$w/d12"; file_scenario d12 f12.toml
row "init.frame beyond the last frame" -- run f12.toml --set init.frame=5 --out o
row "dump: species.big.count is not the dump's (5 against 1)" -- run f12.toml --set species.big.count=5 --out o
sed 's/^ITEM: BOX BOUNDS pp ff pp$/ITEM: BOX BOUNDS ff ff pp/' "$w/d12" > "$w/d13"; file_scenario d13 f13.toml
row "dump: x not periodic (BOX BOUNDS ff ff pp)" -- run f13.toml --out o
sed 's/^0 40$/0 4g0/' "$w/d12" > "$w/d14"; file_scenario d14 f14.toml
row "dump: bounds line '0 4g0'" -- run f14.toml --out o
sed 's/^2 2 0.35/2 2e300 0.35/' "$w/d12" > "$w/d15"; file_scenario d15 f15.toml
row "dump: atom type 2e300" -- run f15.toml --out o
# Output folders.
mkdir -p "$w/full" && touch "$w/full/x";              row "non-empty --out without --force" -- run "$stripes" --out full
touch "$w/afile";                                     row "--out is a file (with --force)" -- run "$stripes" --out afile --force
mkdir -p "$w/runs/ty" && touch "$w/runs/ty/x";        row "the default output folder (no --out) is not empty" -- run ty.toml
# Checkpoints and resume: a run interrupted by SIGINT gives the checkpoint.
(cd "$w" || exit
 "$bin" run "$stripes" "${short[@]}" --set run.duration=60 --no-video --out r >/dev/null 2>&1 & p=$!
 # SIGINT once the run loop has begun (its summary.json exists).
 for _ in $(seq 600); do [ -f r/summary.json ] && break; sleep 0.05; done
 sleep 0.5; kill -INT $p; wait $p) >/dev/null 2>&1
[ -f "$w/r/checkpoint.bin" ] || echo "bad_inputs.sh: the interrupted run left no checkpoint" >&2
cp -r "$w/r" "$w/r0"
row "resume: not a folder" -- resume nofolder
printf 'x' > "$w/r/checkpoint.prev.bin"
cp "$w/r/checkpoint.bin" "$w/good.bin"
python3 - "$w/r/checkpoint.bin" <<'PY'
import sys; p=sys.argv[1]; b=bytearray(open(p,'rb').read()); b[len(b)//2]^=0x40; open(p,'wb').write(b)
PY
row "resume: checkpoint with one flipped bit (the previous one damaged too)" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"; cp "$w/r/checkpoint.bin" "$w/r/checkpoint.prev.bin"
python3 - "$w/r/checkpoint.bin" <<'PY'
import sys; p=sys.argv[1]; b=open(p,'rb').read(); open(p,'wb').write(b[:len(b)//3])
PY
row "resume: truncated checkpoint (an intact previous one)" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"
python3 - "$w/r/checkpoint.bin" <<'PY'
import sys, struct, zlib
p=sys.argv[1]; b=bytearray(open(p,'rb').read()); b[8:12]=struct.pack('<I',2); b[28:32]=struct.pack('<I',zlib.crc32(bytes(b[:28]))); open(p,'wb').write(b)
PY
row "resume: checkpoint of format version 2" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"; echo "# edited" >> "$w/r/scenario.toml"
row "resume: scenario.toml edited after the checkpoint" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"; truncate -s 1000 "$w/r/dump.lammpstrj"
row "resume: dump.lammpstrj cut shorter than the checkpoint records" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"; printf 'X' | dd of="$w/r/series.csv" bs=1 seek=100 conv=notrunc 2>/dev/null
row "resume: series.csv changed before the checkpoint's offset" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"; cp "$stripes" "$w/r/checkpoint.bin"
row "resume: a text file as checkpoint.bin" -- resume r
rm -rf "$w/r"; cp -r "$w/r0" "$w/r"; rm "$w/r/checkpoint.bin"
row "resume: no checkpoint.bin" -- resume r
# Command line.
row "unknown flag" -- run "$stripes" --no-such-flag
row "\`--threads -1\`" -- run "$stripes" --threads -1
row "render: folder without a dump" -- render "$w"
mkdir -p "$w/rv" && cp "$stripes" "$w/rv/scenario.toml" && printf '%s1 1 0.5 1 1 0 0\n2 2 0.35 3 3 0 0\n' "$dump_head" > "$w/rv/dump.lammpstrj"
row "render: \`--video video.mp4\` (the run's own video)" -- render rv --video video.mp4
row "render: \`--video ../x.mp4\` (outside the folder)" -- render rv --video ../x.mp4
printf 'x' > "$w/afile"
row "\`--out\` under a file" -- run ty.toml --out afile/sub
row "\`--out\` in /proc" -- run ty.toml --out /proc/trayseg_out
row "sweep: a grid value that is not a number" -- sweep ty.toml --grid species.small.area_fraction=0.2,abc --out sw
row "stability: \`--only\` matching no case" -- stability --only nosuchcase --out st
row "render: \`--stride 0\`" -- render rv --stride 0
