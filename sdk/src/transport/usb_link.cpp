#include "slv/transport/usb_link.hpp"

#include <algorithm>
#include <memory>
#include <vector>

#include "slv/protocol/commands.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/transport/usb_byte_queue.hpp"
#include "slv/transport/usb_sensor.hpp"

namespace slv::transport {

LinkStatus link_status_of(UsbErrorCode code) {
    switch (code) {
        case UsbErrorCode::NotFound: return LinkStatus::NotFound;
        case UsbErrorCode::PermissionDenied: return LinkStatus::PermissionDenied;
        case UsbErrorCode::Busy: return LinkStatus::Busy;
        case UsbErrorCode::Gone: return LinkStatus::Gone;
        case UsbErrorCode::Timeout: return LinkStatus::Timeout;
        case UsbErrorCode::Closed: return LinkStatus::Closed;
        case UsbErrorCode::BadReply:
        case UsbErrorCode::Refused:
        case UsbErrorCode::Io: return LinkStatus::IoError;
    }
    return LinkStatus::IoError;
}

namespace {

class UsbLink final : public ByteLink {
public:
    explicit UsbLink(const UsbLinkOptions& options)
        : queue_(std::make_shared<UsbByteQueue>(std::max<std::size_t>(options.queue_bytes, protocol::kMaxFrameSize))) {
        UsbSensorOptions o;
        o.serial = options.serial;
        o.vendor_id = options.vendor_id;
        o.product_id = options.product_id;
        o.reconnect = false;  // the LiveSource reconnects (its Connector opens a new link)
        UsbSensorCallbacks c;
        // The callbacks hold the queue, not the link: they may still run while close() joins.
        std::shared_ptr<UsbByteQueue> s = queue_;
        c.on_bytes = [s](std::span<const std::uint8_t> b, std::int64_t) { s->push_stream(b); };
        c.on_event = [s](const UsbEvent& e) {
            // The sensor's own message says to open it again: here the LiveSource does that.
            if (e.kind == UsbEventKind::Disconnected) {
                s->fail(LinkStatus::Gone, "the sensor left the bus (unplugged, or it reset); reconnecting when it is back");
            }
        };
        sensor_ = std::make_unique<UsbSensor>(std::move(o), std::move(c));
        const UsbSensorInfo info = sensor_->info();
        queue_->set_name("usb sensor " + info.serial + " (bus " + std::to_string(info.bus) + ", address " + std::to_string(info.address) +
                         ")");
    }
    ~UsbLink() override { close(); }

    void start_streaming() { (void)sensor_->start_streaming(); }

    LinkResult read(std::span<std::uint8_t> into, std::chrono::milliseconds timeout) override {
        if (!sensor_) return {LinkStatus::Closed, 0, name() + ": read after close; open the source again"};
        return queue_->read(into, timeout);
    }

    // The frame goes over HID; its reply joins the read stream at the next packet boundary.
    // `timeout` is not used: the sensor's command_timeout bounds the exchange.
    LinkResult write(std::span<const std::uint8_t> frame, std::chrono::milliseconds) override {
        if (!sensor_) return {LinkStatus::Closed, 0, name() + ": write after close; open the source again"};
        protocol::Reply reply;
        try {
            reply = sensor_->send_frame(frame);
        } catch (const UsbError& e) {
            return {link_status_of(e.code()), 0, name() + ": " + e.what()};
        }
        std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
        const std::size_t size = protocol::encode_reply(reply, payload);
        std::vector<std::uint8_t> out(protocol::kFrameOverhead + size);
        const protocol::EncodeResult r =
            protocol::encode_frame(protocol::reply_type(reply.command), reply_sequence_++, std::span(payload).first(size), out);
        if (size == 0 || r.error != protocol::FrameError::None) {
            return {LinkStatus::IoError, 0,
                    name() + ": the device's reply to " + describe(reply.command) + " cannot be passed on (" +
                        (size == 0 ? std::string("its reason is too long") : describe(r.error)) + "); update the SDK or the firmware"};
        }
        queue_->push_reply(std::move(out));
        return {LinkStatus::Ok, frame.size(), {}};
    }

    void close() override {
        if (sensor_) sensor_->close();
        sensor_.reset();
    }

    [[nodiscard]] std::string name() const override { return queue_->name(); }

private:
    std::shared_ptr<UsbByteQueue> queue_;
    std::unique_ptr<UsbSensor> sensor_;
    std::uint32_t reply_sequence_ = 0;
};

}  // namespace

LinkOpen open_usb(const UsbLinkOptions& options) {
    try {
        auto link = std::make_unique<UsbLink>(options);
        if (options.start_streaming) link->start_streaming();
        return {std::move(link), LinkStatus::Ok, {}};
    } catch (const UsbError& e) {
        return {nullptr, link_status_of(e.code()), std::string("usb: ") + e.what()};
    }
}

}  // namespace slv::transport
