#!/usr/bin/env bash
# Run MYSTRAN SOL 103 (normal modes, EIGRL Lanczos) on a NASTRAN deck and print
# the natural frequencies in Hz, one per line, ascending (rigid-body modes included).
#
# usage: mystran/run_mystran.sh DECK.bdf [--keep DIR] [--mass]
#
#   MYSTRAN=/path/to/mystran   binary (default /work/mystran/src/Binaries/mystran)
#   --keep DIR                 run in DIR and keep the F06/ERR/OP2 files there
#                              (default: a temporary directory, removed afterwards)
#   --mass                     add PARAM GRDPNT 0 and print MYSTRAN's total mass on stderr
#                              (slow on large models: ~20 s at 2,000 grids)
#
# The deck may be a complete NASTRAN input (executive "SOL 103", "CEND", case
# control with METHOD = <EIGRL id>, BEGIN BULK ... ENDDATA), which is what every
# deck in ../decks is, or bulk data only: then the script prepends
#   SOL 103 / CEND / METHOD = <first EIGRL id> [/ SPC = <first SPC/SPC1 id>] / BEGIN BULK
# Everything else is passed to MYSTRAN unchanged. The wall time of the MYSTRAN run
# is reported on stderr. Exit status: 0 on success, 1 on usage or MYSTRAN error.
set -euo pipefail

MYSTRAN=${MYSTRAN:-/work/mystran/src/Binaries/mystran}

usage() { echo "usage: $0 DECK.bdf [--keep DIR] [--mass]" >&2; exit 1; }
[[ $# -ge 1 ]] || usage
deck=$1; shift
keep=""
mass=""
while [[ $# -gt 0 ]]; do
    case $1 in
        --keep) [[ $# -ge 2 ]] || usage; keep=$2; shift 2 ;;
        --mass) mass=1; shift ;;
        *) usage ;;
    esac
done
[[ -f $deck ]] || { echo "error: no deck $deck" >&2; exit 1; }
[[ -x $MYSTRAN ]] || { echo "error: MYSTRAN binary $MYSTRAN not found (see mystran/MYSTRAN.md)" >&2; exit 1; }

if [[ -n $keep ]]; then
    mkdir -p "$keep"; work=$(cd "$keep" && pwd)
else
    work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fi
name=model
input="$work/$name.bdf"

# Complete deck (has an executive SOL line before BEGIN BULK)?
if awk 'toupper($0) ~ /^ *BEGIN +BULK/ {exit 1} toupper($0) ~ /^ *SOL +/ {found=1; exit 0} END {exit !found}' "$deck"; then
    cp "$deck" "$input"
else
    # first field of a small-field or comma-separated card, upper-cased
    sid_of() {
        awk -v card="$1" '
            { line = toupper($0) }
            line ~ /^\$/ { next }
            {
                if (index(line, ",") > 0) { n = split(line, f, ","); c = f[1]; id = f[2] }
                else { c = substr(line, 1, 8); id = substr(line, 9, 8) }
                gsub(/[ *]/, "", c); gsub(/ /, "", id)
                if (c == card) { print id; exit }
            }' "$deck"
    }
    method=$(sid_of EIGRL)
    [[ -n $method ]] || { echo "error: bulk-data-only deck without an EIGRL card" >&2; exit 1; }
    spc=$(sid_of SPC1); [[ -n $spc ]] || spc=$(sid_of SPC)
    {
        echo "SOL 103"
        echo "CEND"
        echo "TITLE = $(basename "$deck")"
        echo "METHOD = $method"
        [[ -n $spc ]] && echo "SPC = $spc"
        grep -qi '^ *BEGIN \+BULK' "$deck" || echo "BEGIN BULK"
        cat "$deck"
        grep -qi '^ *ENDDATA' "$deck" || echo "ENDDATA"
    } > "$input"
fi

# --mass: ask for the grid-point weight generator (rigid-body mass about the basic origin)
# and report the total mass MYSTRAN assembled. Off by default: it is slow on large models.
if [[ -n $mass ]]; then
    awk '{ print } toupper($0) ~ /^ *BEGIN +BULK/ && !done { print "PARAM   GRDPNT  0"; done = 1 }' "$input" > "$input.tmp"
    mv "$input.tmp" "$input"
fi

start=$(date +%s.%N)
if ! (cd "$work" && "$MYSTRAN" "$name.bdf" > "$name.log" 2>&1); then
    echo "error: MYSTRAN failed, see $work/$name.log and $work/$name.ERR" >&2
    tail -n 20 "$work/$name.log" >&2 || true
    exit 1
fi
end=$(date +%s.%N)
f06="$work/$name.F06"
[[ -f $f06 ]] || { echo "error: MYSTRAN wrote no F06" >&2; tail -n 20 "$work/$name.log" >&2; exit 1; }
if grep -q '^ \*ERROR' "$f06"; then
    echo "error: MYSTRAN reported errors (see $f06):" >&2
    grep -A1 '^ \*ERROR' "$f06" | head -n 20 >&2
    exit 1
fi

# The table after "R E A L   E I G E N V A L U E S": MODE, ORDER, EIGENVALUE, RADIANS, CYCLES, GEN MASS, GEN STIFF.
freqs=$(awk '
    /R E A L   E I G E N V A L U E S/ { intable = 1; n = 0; next }
    intable && NF == 7 && $1 ~ /^[0-9]+$/ { print $5; n++; next }
    intable && n > 0 && NF == 0 { intable = 0 }
' "$f06" | sort -g)
[[ -n $freqs ]] || { echo "error: no eigenvalue table in $f06" >&2; exit 1; }
printf '%s\n' "$freqs" | awk '{ printf "%.6e\n", $1 }'
if [[ -n $mass ]]; then
    awk '/Rigid body mass matrix/ { getline; getline; printf "mystran total mass: %s kg\n", $2; exit }' "$f06" >&2
fi
printf 'mystran wall time: %.2f s (%s)\n' "$(awk -v a="$start" -v b="$end" 'BEGIN{print b-a}')" "$(basename "$deck")" >&2
