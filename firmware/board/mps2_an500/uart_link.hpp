#pragma once
// The link on QEMU's mps2-an500: CMSDK APB UART0, polled, with software FIFOs so that write()
// and read() never block. service() moves bytes between the FIFOs and the UART's one-byte
// transmit and receive registers; call it often (the frame loop calls it between stages).
#include <array>
#include <cstddef>
#include <cstdint>

#include "../board.hpp"

namespace slv::board::mps2 {

class UartLink final : public Link {
public:
    static constexpr std::size_t kTxCapacity = 16384;  // power of two
    static constexpr std::size_t kRxCapacity = 1024;

    // Enables TX and RX at the fastest rate (BAUDDIV 16: 1.5625 Mbaud from 25 MHz).
    explicit UartLink(std::uint32_t base);
    void init();

    std::size_t write(std::span<const std::uint8_t> bytes) override;
    std::size_t read(std::span<std::uint8_t> out) override;
    void service() override;
    [[nodiscard]] std::size_t pending() const override { return tx_count_; }
    // bytes_lost_in: the UART's receive overrun flag seen, or the receive FIFO full.
    [[nodiscard]] LinkCounters counters() const override { return counters_; }

    // Services until every buffered byte is in the UART (blocking; for the end of a run).
    void flush();

private:
    std::uint32_t base_;
    std::array<std::uint8_t, kTxCapacity> tx_{};
    std::size_t tx_head_ = 0;  // next byte to send
    std::size_t tx_count_ = 0;
    std::array<std::uint8_t, kRxCapacity> rx_{};
    std::size_t rx_head_ = 0;
    std::size_t rx_count_ = 0;
    LinkCounters counters_{};
};

}  // namespace slv::board::mps2
