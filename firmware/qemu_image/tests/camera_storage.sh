#!/usr/bin/env bash
# The QEMU camera and table storage: a golden frame read in frame mode and again row by row gives
# the same rows; a truncated PGM is refused as "Truncated" with its file named; a golden sheet
# table read through the storage and written back is the same file.
source "$(dirname "$0")/common.sh"
frame="$SLV_GOLDEN_DIR/straight_pipe_noisy.pgm"
head -c 100000 "$frame" >"$work/truncated.pgm"
table="$SLV_GOLDEN_DIR/sheets_linear_laser1.table"
run_image none "$SLV_FIRMWARE_ELF" camera-check "$frame" "$work/truncated.pgm" "$table" "$work/copy.table" 2>"$work/stderr"
status=$?
cat "$work/stderr"
check "the image exits 0 (its own checks passed)" test "$status" -eq 0
check "frame and row modes agree on all 1024 rows" grep -q "^camera-check frame 1280 x 1024 rows 1024 differing 0 " "$work/stderr"
check "the truncated file is refused by name" \
  grep -q "^camera-check bad file: camera error: frame lost: $work/truncated.pgm: frame file has fewer pixels" "$work/stderr"
check "the table written back is the table read" cmp "$table" "$work/copy.table"
exit $((failures > 0))
