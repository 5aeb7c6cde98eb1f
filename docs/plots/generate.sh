#!/bin/sh
# Draws the plots of docs/plots/ with the release binaries: each scenario of
# tests/sim_scenarios.rs flown once. Run from the repository's root: sh docs/plots/generate.sh
# Example 3's plot needs the paper's listings in ../shared/paper/ and is skipped without them.
set -eu

cargo build --release --quiet --bin tmlc --bin tmlrt
tmlc=target/release/tmlc
tmlrt=target/release/tmlrt
out=docs/plots
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

$tmlc missions/search_5_1.xml -o "$tmp/search.bin"
sed '/<skill name="AVOID_OBSTACLES"\/>/d' missions/search_5_1.xml > "$tmp/straight.xml"
$tmlc "$tmp/straight.xml" -o "$tmp/straight.bin"
$tmlc missions/imav2016.xml -o "$tmp/imav.bin"

# fly NAME BIN [tmlrt options...]: the exit code is the scenario's (0, 3 or 4), not an error.
fly() {
    name=$1 bin=$2
    shift 2
    code=0
    $tmlrt "$bin" --sim --plot "$out/$name.svg" "$@" > "$tmp/$name.progress" || code=$?
    case $code in
        0 | 3 | 4) echo "$out/$name.svg (exit $code)" ;;
        *) echo "$name: tmlrt exited with $code" >&2 && exit 1 ;;
    esac
}

fly search_empty_room "$tmp/search.bin" --world missions/worlds/empty_room.toml
fly search_pole "$tmp/search.bin"
fly search_no_avoidance "$tmp/straight.bin" --no-flight-checks
fly search_marker_east "$tmp/search.bin" --world missions/worlds/marker_east.toml
fly search_marker_north "$tmp/search.bin" --world missions/worlds/marker_north.toml
fly search_marker_west "$tmp/search.bin" --world missions/worlds/marker_west.toml
fly search_battery_drop "$tmp/search.bin" --world missions/worlds/battery_drop.toml
fly imav2016 "$tmp/imav.bin" --world missions/imav_world.toml
$tmlc missions/feasibility_in_flight.xml -o "$tmp/fif.bin"
fly feasibility_in_flight "$tmp/fif.bin" --world missions/worlds/obstacle_appears.toml

paper=../shared/paper
if [ -f "$paper/example1_mission.xml" ] && [ -f "$paper/example3_event_fragment.xml" ]; then
    # Example 3 is a handler: it goes into Example 1, whose first task it names.
    handler=$(tr '\n' ' ' < "$paper/example3_event_fragment.xml")
    sed "s|</event_handling>|$handler</event_handling>|" "$paper/example1_mission.xml" \
        > "$tmp/example3.xml"
    $tmlc "$tmp/example3.xml" -o "$tmp/example3.bin" 2> "$tmp/example3.warnings"
    fly example3_takeoff_failure "$tmp/example3.bin" --world missions/worlds/takeoff_failure.toml
else
    echo "skipped example3_takeoff_failure: $paper is absent" >&2
fi
