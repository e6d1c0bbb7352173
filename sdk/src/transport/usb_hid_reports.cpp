#include "slv/transport/usb_hid_reports.hpp"

#include <algorithm>

namespace slv::transport {

std::vector<HidReport> frame_to_reports(std::span<const std::uint8_t> frame) {
    std::vector<HidReport> reports;
    for (std::size_t at = 0; at < frame.size(); at += kHidReportFrameBytes) {
        const std::size_t n = std::min(kHidReportFrameBytes, frame.size() - at);
        HidReport r{};
        r[0] = static_cast<std::uint8_t>(n);
        std::copy_n(frame.data() + at, n, r.begin() + 1);
        reports.push_back(r);
    }
    return reports;
}

const char* describe(HidReportStatus status) {
    switch (status) {
        case HidReportStatus::Ok: return "ok";
        case HidReportStatus::WrongSize: return "HID report of the wrong size (not 64 bytes)";
        case HidReportStatus::Empty: return "HID report without frame bytes (count 0)";
        case HidReportStatus::BadCount: return "HID report whose byte count is above 63";
    }
    return "unknown HID report status";
}

HidReportStatus report_bytes(std::span<const std::uint8_t> report, std::span<const std::uint8_t>& bytes) {
    bytes = {};
    if (report.size() != kHidReportBytes) return HidReportStatus::WrongSize;
    const std::size_t n = report[0];
    if (n == 0) return HidReportStatus::Empty;
    if (n > kHidReportFrameBytes) return HidReportStatus::BadCount;
    bytes = report.subspan(1, n);
    return HidReportStatus::Ok;
}

}  // namespace slv::transport
