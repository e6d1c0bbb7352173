// The firmware image of the extraction core: runs the shared stripe extraction on the camera's
// frame buffer. On the board the camera DMA fills the buffer; under QEMU it is all zero.
#include <array>
#include <bit>
#include <cstdint>

#include <slv/image/image_view.hpp>
#include <slv/stripe/extractor.hpp>

// In external RAM (image.ld: .ext_ram at 0x60000000, NOLOAD). Not static: the DMA writes it
// behind the compiler's back, so it must not be treated as a never-written, all-zero array.
[[gnu::section(".ext_ram.frame")]] alignas(32) std::uint8_t slv_frame_buffer[slv::image::kMaxHeight][slv::image::kMaxWidth];

namespace {
// Static, not on the stack: its buffers count in the static RAM budget (size-report.txt).
slv::stripe::StripeExtractor extractor;
// The two lasers' sheet tables, built on the host from the calibration and uploaded (the upload
// command comes with the firmware issue). Until then they are empty and the extractor refuses them.
// Zero bytes (not the type's initialisers), so that 2 x 24 KiB go to .bss, not to flash as .data.
slv::triangulation::CompactSheetTable sheet_tables[2] = {
    std::bit_cast<slv::triangulation::CompactSheetTable>(std::array<std::uint8_t, sizeof(slv::triangulation::CompactSheetTable)>{}),
    std::bit_cast<slv::triangulation::CompactSheetTable>(std::array<std::uint8_t, sizeof(slv::triangulation::CompactSheetTable)>{})};
}  // namespace

int main() {
    const slv::image::ImageView view{&slv_frame_buffer[0][0], slv::image::kMaxWidth, slv::image::kMaxHeight,
                                     slv::image::kMaxWidth};
    const slv::stripe::ExtractionSettings settings{};
    if (!slv::stripe::validate(settings).ok) {
        return 2;  // the default settings must be valid
    }
    // No table uploaded yet: the extractor must refuse the geometry and extract nothing.
    const slv::stripe::SheetGeometry geometry{{&sheet_tables[0], &sheet_tables[1]}};
    const bool refused = !extractor.configure(settings, geometry).ok;
    const auto& result = extractor.extract(view);
    // Keep the result alive: the packet encoder that will send it comes with the firmware issue.
    __asm__ volatile("" : : "r"(&result) : "memory");
    return refused && result.status == slv::stripe::FrameStatus::NotConfigured ? 0 : 1;
}
