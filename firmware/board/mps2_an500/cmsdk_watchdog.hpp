#pragma once
// The watchdog on QEMU's mps2-an500: the CMSDK APB watchdog (25 MHz counter). It is started with
// its interrupt only: on expiry the NMI runs the core's hook (the stuck loop is counted), the
// board reports it on the host's stderr and stops the run (exit status kWatchdogExitStatus).
// A real board would enable the reset as well and count the expiry across it.
#include <cstdint>

#include "../board.hpp"

namespace slv::board::mps2 {

inline constexpr int kWatchdogExitStatus = 3;

class CmsdkWatchdog final : public Watchdog {
public:
    void start(std::uint32_t timeout_us, ExpiryHook hook, void* context) override;
    void kick() override;
    [[nodiscard]] std::uint32_t expiries() const override { return 0; }  // a QEMU run stops at the first

    void on_expiry();  // from the NMI

private:
    ExpiryHook hook_ = nullptr;
    void* context_ = nullptr;
    std::uint32_t timeout_us_ = 0;
};

CmsdkWatchdog& cmsdk_watchdog();

}  // namespace slv::board::mps2
