#!/usr/bin/env bash
# The line-streaming image (slv_firmware_qemu_line: rows from the camera one at a time, no frame
# buffer) against the whole-frame image on the same frames: two streams of one golden case each
# (a case named k times is k frames of one stream; the second case reconfigures the loop). Each
# stream's first two frames acquire the stripes (line_mode 2, no stripes), the rest are tracked
# (line_mode 1) with the whole-frame image's status and attribution, and their centres are the
# whole-frame image's in all but a few columns (no walk to the silhouette ends when tracking).
source "$(dirname "$0")/common.sh"
: "${SLV_FIRMWARE_LINE_ELF:?}"
args=()
for i in 1 2 3 4 5; do args+=("$SLV_GOLDEN_DIR/straight_pipe_noisy.expected"); done
for i in 1 2 3; do args+=("$SLV_GOLDEN_DIR/yawed_pipe_rolled.expected"); done
run_image "file:$work/line.txt" "$SLV_FIRMWARE_LINE_ELF" run "${args[@]}" 2>"$work/line.err"
line_status=$?
run_image "file:$work/whole.txt" "$SLV_FIRMWARE_ELF" run "${args[@]}" 2>"$work/whole.err"
whole_status=$?
cat "$work/line.err"
check "both images exit 0" test "$line_status" -eq 0 -a "$whole_status" -eq 0
check "8 results from the line image" test "$(grep -c '^result$' "$work/line.txt")" -eq 8
modes=$(grep '^line_mode ' "$work/line.txt" | awk '{print $2}' | tr '\n' ' ')
check "line modes: acquire 2, track 3; acquire 2, track 1 (got: $modes)" test "$modes" = "2 2 1 1 1 2 2 1 "
check "the whole-frame image prints no line mode" bash -c "! grep -q '^line_mode' '$work/whole.txt'"
# One file per result section: frame_<n>.txt.
split_results() {  # split_results <uart text> <prefix>
  awk -v p="$2" '/^result$/ {n++} {print > (p n ".txt")}' "$1"
}
split_results "$work/line.txt" "$work/line_"
split_results "$work/whole.txt" "$work/whole_"
same_columns=0
all_columns=0
for n in 3 4 5 8; do
  check "frame $n: the whole frame's status" test "$(grep '^status ' "$work/line_$n.txt")" = "$(grep '^status ' "$work/whole_$n.txt")"
  check "frame $n: the whole frame's attribution" \
    test "$(grep '^attribution ' "$work/line_$n.txt")" = "$(grep '^attribution ' "$work/whole_$n.txt")"
  grep '^c ' "$work/line_$n.txt" | sort >"$work/lc"
  grep '^c ' "$work/whole_$n.txt" | sort >"$work/wc"
  same_columns=$((same_columns + $(comm -12 "$work/lc" "$work/wc" | wc -l)))
  all_columns=$((all_columns + $(wc -l <"$work/wc")))
done
echo "tracked frames: $same_columns of $all_columns whole-frame centre lines the same"
check "tracked centres: at least 97 % the whole frame's" test $((same_columns * 100)) -ge $((all_columns * 97))
check "frames_seen 8" grep -q "^telemetry frames_seen 8$" "$work/line.err"
check "frames_emitted 8" grep -q "^telemetry frames_emitted 8$" "$work/line.err"
check "nothing dropped" bash -c "! grep -E '^telemetry dropped [0-9]+ [1-9]' '$work/line.err'"
exit $((failures > 0))
