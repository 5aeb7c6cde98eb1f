#!/bin/sh
# Counts the instructions (callgrind) of the same workloads at two revisions, built side by
# side: the figures of docs/performance.md's "Before and after" table. Instruction counts do
# not move with the machine's load, as times do. Run from the repository's root:
#
#   sh benches/before_after.sh BASE [AFTER]      # AFTER defaults to HEAD
#
# Needs valgrind and python3. Builds both revisions in release (a few minutes each).
set -eu
base=$1
after=${2:-HEAD}
tmp=$(mktemp -d)
trap 'git worktree remove --force "$tmp/a" 2>/dev/null; git worktree remove --force "$tmp/b" 2>/dev/null; rm -rf "$tmp"' EXIT

git worktree add --quiet --detach "$tmp/a" "$base"
git worktree add --quiet --detach "$tmp/b" "$after"
for side in a b; do
    (cd "$tmp/$side" && CARGO_TARGET_DIR="$tmp/$side/target" \
        cargo build --release --quiet --bin tmlc --bin tmlrt)
done

# A generated mission of 10^4 tasks: absolute, relative and memorized legs, turns, waits,
# a skill, a condition and two events, valid for both revisions' built-in profile.
python3 - "$tmp/big.xml" <<'PY'
import sys
n = 10000
out = ['<mission name="generated">',
       '<task name="t0"><action name="TAKE_OFF"/></task>',
       '<task name="t1"><action name="MEMORIZE_POINT"><argument name="coordinates" label="home"/></action></task>']
body = [
    '<action name="GO_TO_POINT"><argument name="coordinates" value="(5.0, 6.0, 1.0)"/></action>',
    '<action name="ROTATE_YAW"><argument name="orientation angle" value="90"/></action>',
    '<action name="WAIT"><argument name="duration" value="1"/></action>',
    '<action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action>',
    '<action name="STABILIZE"/>',
]
for i in range(2, n):
    skill = '<skill name="RECOGNIZE_ARUCO_MARKERS"/>' if i % 10 == 0 else ''
    cond = ('<condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="20"/>'
            if i % 7 == 0 else '')
    out.append(f'<task name="t{i}">{skill}{cond}{body[i % len(body)]}</task>')
out.append(f'<task name="t{n}"><action name="LAND"/></task>')
out.append('<event_handling>'
           '<event name="Low battery"><condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="15"/>'
           '<action name="LAND"/><termination mode="ABORT_MISSION"/></event>'
           '<event name="Seen"><condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="1"/>'
           '<action name="FLIP"/><termination mode="CONTINUE"/></event>'
           '</event_handling></mission>')
open(sys.argv[1], 'w').write('\n'.join(out) + '\n')
PY
sed '/<skill name="AVOID_OBSTACLES"\/>/d' missions/search_5_1.xml > "$tmp/straight.xml"
printf '[action.EXPLORE_SPACE]\nduration = inf\n' > "$tmp/hold.toml"

# count COMMAND...: the instructions the command executes (its exit code ignored).
count() {
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --log-file="$tmp/cg.log" \
        "$@" > /dev/null 2>&1 || true
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/cg.log"
}


echo "| workload | $base | $after | change |"
echo "|---|---:|---:|---:|"
for side in a b; do
    t=$tmp/$side/target/release
    $t/tmlc missions/search_5_1.xml -o "$tmp/$side.search.bin"
    $t/tmlc "$tmp/straight.xml" -o "$tmp/$side.straight.bin"
    $t/tmlc missions/imav2016.xml -o "$tmp/$side.imav.bin"
done
for w in check_big compile_big check_imav sim_straight sim_pole sim_imav idle_20k idle_120k; do
    for side in a b; do
        c=$tmp/$side/target/release/tmlc
        r=$tmp/$side/target/release/tmlrt
        case $w in
            check_big) set -- "$c" "$tmp/big.xml" --check ;;
            compile_big) set -- "$c" "$tmp/big.xml" -o "$tmp/$side.big.bin" ;;
            check_imav) set -- "$c" missions/imav2016.xml --check ;;
            sim_straight) set -- "$r" "$tmp/$side.straight.bin" --sim --world missions/worlds/empty_room.toml ;;
            sim_pole) set -- "$r" "$tmp/$side.search.bin" --sim ;;
            sim_imav) set -- "$r" "$tmp/$side.imav.bin" --sim --world missions/imav_world.toml ;;
            idle_20k) set -- "$r" "$tmp/$side.imav.bin" --script "$tmp/hold.toml" --max-steps 20000 ;;
            idle_120k) set -- "$r" "$tmp/$side.imav.bin" --script "$tmp/hold.toml" --max-steps 120000 ;;
        esac
        eval "n_${w}_$side=\$(count \"\$@\" | tail -1)"
    done
done
for w in check_big compile_big check_imav sim_straight sim_pole sim_imav; do
    eval "a=\$n_${w}_a b=\$n_${w}_b"
    echo "$w $a $b" | awk '{printf "| %s | %.2f M | %.2f M | %+.1f %% |\n", $1, $2/1e6, $3/1e6, ($3-$2)*100/$2}'
done
# The idle step: the difference of two runs that differ only in 100 000 idle steps.
echo "$n_idle_20k_a $n_idle_120k_a $n_idle_20k_b $n_idle_120k_b" | awk '{a=($2-$1)/100000; b=($4-$3)/100000;
    printf "| idle_step (per step) | %.0f | %.0f | %+.1f %% |\n", a, b, (b-a)*100/a}'
