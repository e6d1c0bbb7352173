#include "slv/transport/usb_byte_queue.hpp"

#include <algorithm>

#include "slv/protocol/packet_parser.hpp"

namespace slv::transport {

UsbByteQueue::UsbByteQueue(std::size_t capacity) : capacity_(capacity), boundary_(std::make_unique<protocol::PacketParser>()) {}

UsbByteQueue::~UsbByteQueue() = default;

void UsbByteQueue::set_name(std::string name) {
    std::lock_guard lock(mutex_);
    name_ = std::move(name);
}

std::string UsbByteQueue::name() const {
    std::lock_guard lock(mutex_);
    return name_;
}

bool UsbByteQueue::room_for(std::size_t n) {
    if (bytes_.size() + n <= capacity_) return true;
    if (failure_ == LinkStatus::Ok) {
        failure_ = LinkStatus::Overrun;
        failure_message_ = name_ + ": the reader fell behind: " + std::to_string(capacity_) +
                           " bytes of the stream were waiting and more arrived, so the link ends here instead of dropping them; "
                           "read (next()) more often or raise UsbLinkOptions::queue_bytes; reconnecting";
    }
    return false;
}

void UsbByteQueue::put_replies() {
    while (!replies_.empty() && room_for(replies_.front().size())) {
        bytes_.insert(bytes_.end(), replies_.front().begin(), replies_.front().end());
        replies_.pop_front();
    }
}

void UsbByteQueue::push_stream(std::span<const std::uint8_t> in) {
    {
        std::lock_guard lock(mutex_);
        if (failure_ != LinkStatus::Ok) return;
        const auto ignore = [](const protocol::Packet&) {};
        std::size_t at = 0;
        while (at < in.size()) {
            std::size_t end = in.size();
            if (replies_.empty()) {
                boundary_->feed(in.subspan(at), ignore);
            } else {
                // Byte by byte only while a reply waits (one per command): up to the next boundary.
                end = at;
                while (end < in.size()) {
                    boundary_->feed(in.subspan(end++, 1), ignore);
                    if (boundary_->buffered() == 0) break;
                }
            }
            if (!room_for(end - at)) break;
            bytes_.insert(bytes_.end(), in.begin() + static_cast<std::ptrdiff_t>(at), in.begin() + static_cast<std::ptrdiff_t>(end));
            at = end;
            if (boundary_->buffered() == 0) put_replies();
        }
    }
    arrived_.notify_all();
}

void UsbByteQueue::push_reply(std::vector<std::uint8_t> frame) {
    {
        std::lock_guard lock(mutex_);
        if (failure_ != LinkStatus::Ok) return;
        replies_.push_back(std::move(frame));
        if (boundary_->buffered() == 0) put_replies();
    }
    arrived_.notify_all();
}

void UsbByteQueue::fail(LinkStatus status, const std::string& message) {
    {
        std::lock_guard lock(mutex_);
        if (failure_ == LinkStatus::Ok) {
            failure_ = status;
            failure_message_ = name_ + ": " + message;
        }
    }
    arrived_.notify_all();
}

LinkResult UsbByteQueue::read(std::span<std::uint8_t> into, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    arrived_.wait_for(lock, timeout, [&] { return !bytes_.empty() || failure_ != LinkStatus::Ok; });
    if (!bytes_.empty()) {
        const std::size_t n = std::min(into.size(), bytes_.size());
        std::copy_n(bytes_.begin(), n, into.begin());
        bytes_.erase(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(n));
        return {LinkStatus::Ok, n, {}};
    }
    if (failure_ != LinkStatus::Ok) return {failure_, 0, failure_message_};
    return {LinkStatus::Timeout, 0, {}};
}

}  // namespace slv::transport
