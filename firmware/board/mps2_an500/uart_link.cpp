#include "uart_link.hpp"

#include "cmsdk.hpp"

namespace slv::board::mps2 {

UartLink::UartLink(std::uint32_t base) : base_(base) {}

void UartLink::init() {
    reg(base_, uart::kBaudDiv) = 16;
    reg(base_, uart::kCtrl) = uart::kCtrlTxEnable | uart::kCtrlRxEnable;
}

std::size_t UartLink::write(std::span<const std::uint8_t> bytes) {
    const std::size_t room = kTxCapacity - tx_count_;
    const std::size_t n = bytes.size() < room ? bytes.size() : room;
    for (std::size_t i = 0; i < n; ++i) {
        tx_[(tx_head_ + tx_count_ + i) & (kTxCapacity - 1)] = bytes[i];
    }
    tx_count_ += n;
    counters_.write_refused += static_cast<std::uint32_t>(bytes.size() - n);
    service();
    return n;
}

std::size_t UartLink::read(std::span<std::uint8_t> out) {
    service();
    std::size_t n = 0;
    while (n < out.size() && rx_count_ > 0) {
        out[n++] = rx_[rx_head_];
        rx_head_ = (rx_head_ + 1) % kRxCapacity;
        --rx_count_;
    }
    return n;
}

void UartLink::service() {
    // Receive first: the UART holds one byte, a second one arriving overruns it.
    for (;;) {
        const std::uint32_t state = reg(base_, uart::kState);
        if ((state & uart::kStateRxOverrun) != 0) {
            ++counters_.bytes_lost_in;
            reg(base_, uart::kState) = uart::kStateRxOverrun;
        }
        if ((state & uart::kStateRxFull) == 0) {
            break;
        }
        const auto byte = static_cast<std::uint8_t>(reg(base_, uart::kData));
        ++counters_.bytes_in;
        if (rx_count_ < kRxCapacity) {
            rx_[(rx_head_ + rx_count_) % kRxCapacity] = byte;
            ++rx_count_;
        } else {
            ++counters_.bytes_lost_in;
        }
    }
    while (tx_count_ > 0 && (reg(base_, uart::kState) & uart::kStateTxFull) == 0) {
        reg(base_, uart::kData) = tx_[tx_head_];
        tx_head_ = (tx_head_ + 1) & (kTxCapacity - 1);
        --tx_count_;
        ++counters_.bytes_out;
    }
}

void UartLink::flush() {
    while (tx_count_ > 0) {
        service();
    }
}

}  // namespace slv::board::mps2
