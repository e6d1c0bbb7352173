#!/usr/bin/env bash
# Overrun detection: a paced camera (one frame every 30 ms of device time, 6 frames) and the
# frame loop; first without interference (no overrun, nothing missed), then with a 70 ms stall
# injected into the extraction of frame 1: exactly one extraction overrun and one frame overrun
# are counted, the frames exposed meanwhile are counted as missed, and every frame seen is
# either emitted or dropped.
source "$(dirname "$0")/common.sh"
frame="$SLV_GOLDEN_DIR/one_stripe.expected"
frames=("$frame" "$frame" "$frame" "$frame" "$frame" "$frame")
value() {  # value <file> <telemetry key>: the number after the key
  sed -n "s/^telemetry $2 \([0-9]*\).*/\1/p" "$1"
}
run_image none "$SLV_FIRMWARE_ELF" run --period 30000 "${frames[@]}" 2>"$work/calm"
calm_status=$?
run_image none "$SLV_FIRMWARE_ELF" run --period 30000 --stall extract 1 70000 "${frames[@]}" 2>"$work/stalled"
stalled_status=$?
echo "== without a stall"; cat "$work/calm"
echo "== with a 70 ms stall in frame 1's extraction"; cat "$work/stalled"
check "both runs exit 0" test "$calm_status" -eq 0 -a "$stalled_status" -eq 0
check "calm: 6 frames emitted" test "$(value "$work/calm" frames_emitted)" = 6
check "calm: no extraction overrun" grep -q "^telemetry stage extract .* overruns 0$" "$work/calm"
check "calm: no frame overrun" test "$(value "$work/calm" frame_overruns)" = 0
check "calm: nothing missed" grep -q "^telemetry dropped 1 0 " "$work/calm"
check "stalled: exactly one extraction overrun" grep -q "^telemetry stage extract .* overruns 1$" "$work/stalled"
check "stalled: its worst extraction time is the stall or more" \
  test "$(sed -n 's/^telemetry stage extract .* worst_us \([0-9]*\) .*/\1/p' "$work/stalled")" -ge 70000
check "stalled: exactly one frame overrun" test "$(value "$work/stalled" frame_overruns)" = 1
missed=$(sed -n 's/^telemetry dropped 1 \([0-9]*\) .*/\1/p' "$work/stalled")
check "stalled: frames exposed during the stall counted as missed ($missed)" test "${missed:-0}" -ge 1
seen=$(value "$work/stalled" frames_seen)
emitted=$(value "$work/stalled" frames_emitted)
check "stalled: seen $seen = emitted $emitted + missed $missed" test "$seen" -eq $((emitted + missed))
exit $((failures > 0))
