// The firmware image of the extraction core: runs the shared stripe extraction on the camera's
// frame buffer. On the board the camera DMA fills the buffer; under QEMU it is all zero.
#include <cstdint>

#include <slv/image/image_view.hpp>
#include <slv/stripe/extractor.hpp>

// In external RAM (image.ld: .ext_ram at 0x60000000, NOLOAD). Not static: the DMA writes it
// behind the compiler's back, so it must not be treated as a never-written, all-zero array.
[[gnu::section(".ext_ram.frame")]] alignas(32) std::uint8_t slv_frame_buffer[slv::image::kMaxHeight][slv::image::kMaxWidth];

namespace {
// Static, not on the stack: its buffers count in the static RAM budget (size-report.txt).
slv::stripe::StripeExtractor extractor;
}  // namespace

int main() {
    const slv::image::ImageView view{&slv_frame_buffer[0][0], slv::image::kMaxWidth, slv::image::kMaxHeight,
                                     slv::image::kMaxWidth};
    if (!extractor.configure(slv::stripe::ExtractionSettings{}).ok) {
        return 2;  // the default settings must be valid
    }
    const auto& result = extractor.extract(view);
    // Keep the result alive: the packet encoder that will send it comes with the firmware issue.
    __asm__ volatile("" : : "r"(&result) : "memory");
    // Under QEMU the buffer is all zero: no stripe is the only right answer.
    return result.status == slv::stripe::FrameStatus::NoStripe ? 0 : 1;
}
