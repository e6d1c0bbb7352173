#pragma once
// A ByteLink over a non-blocking POSIX descriptor (not part of the public API): poll()-based read
// and write with timeouts and errno mapped to LinkStatus. The serial and TCP links are this with
// their own open and their own words for the errors.
#include <cerrno>
#include <string>

#include "slv/transport/byte_link.hpp"

namespace slv::transport::detail {

// strerror of an errno value, thread safe.
[[nodiscard]] std::string error_text(int error_number);

class FdLink : public ByteLink {
public:
    // Takes ownership of `fd` (non-blocking). `gone_advice` ends the message of a link that went
    // away ("check the cable", "is the server still running?").
    FdLink(int fd, std::string name, std::string gone_advice);
    ~FdLink() override;
    FdLink(const FdLink&) = delete;
    FdLink& operator=(const FdLink&) = delete;

    LinkResult read(std::span<std::uint8_t> into, std::chrono::milliseconds timeout) override;
    LinkResult write(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout) override;
    void close() override;
    [[nodiscard]] std::string name() const override { return name_; }

protected:
    [[nodiscard]] LinkResult failure(int error_number, const char* doing) const;
    [[nodiscard]] LinkResult gone(const std::string& why) const;

private:
    int fd_ = -1;
    std::string name_;
    std::string gone_advice_;
};

}  // namespace slv::transport::detail
