#pragma once
// Protocol frames over the HID control interface (docs/usb.md, "HID reports"): a command or reply
// frame (docs/protocol.md framing, CRC included) is cut into 64-byte reports, each
//   byte 0      n, the frame bytes that follow (1..63)
//   bytes 1..n  the next n bytes of the frame
//   the rest    0
// The receiver feeds the bytes of each report to a PacketParser: the frame's own length and CRC
// say where it ends and whether it arrived whole, so a lost report shows as a rejected frame.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace slv::transport {

inline constexpr std::size_t kHidReportBytes = 64;
inline constexpr std::size_t kHidReportFrameBytes = kHidReportBytes - 1;

using HidReport = std::array<std::uint8_t, kHidReportBytes>;

// The reports that carry `frame`, in order (a 530-byte table chunk: 9 reports).
[[nodiscard]] std::vector<HidReport> frame_to_reports(std::span<const std::uint8_t> frame);

enum class HidReportStatus : std::uint8_t {
    Ok,
    WrongSize,  // not kHidReportBytes long
    Empty,      // byte 0 is 0: no frame bytes
    BadCount,   // byte 0 above kHidReportFrameBytes
};

[[nodiscard]] const char* describe(HidReportStatus status);

// The frame bytes `report` carries (in `bytes`, pointing into the report) or why it carries none.
[[nodiscard]] HidReportStatus report_bytes(std::span<const std::uint8_t> report, std::span<const std::uint8_t>& bytes);

}  // namespace slv::transport
