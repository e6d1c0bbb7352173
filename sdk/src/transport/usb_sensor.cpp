#include "slv/transport/usb_sensor.hpp"

#include <hidapi.h>
#include <libusb.h>

#include <atomic>
#include <cstdio>
#include <cwchar>
#include <mutex>
#include <optional>
#include <thread>

#include "slv/device/command_writer.hpp"
#include "slv/navigation/dvl/host_clock.hpp"
#include "slv/protocol/command_types.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/transport/usb_hid_reports.hpp"

namespace slv::transport {

const char* describe(UsbErrorCode code) {
    switch (code) {
        case UsbErrorCode::NotFound: return "sensor not found";
        case UsbErrorCode::PermissionDenied: return "permission denied";
        case UsbErrorCode::Busy: return "sensor busy";
        case UsbErrorCode::Gone: return "sensor gone";
        case UsbErrorCode::Timeout: return "no reply in time";
        case UsbErrorCode::BadReply: return "bad reply";
        case UsbErrorCode::Refused: return "refused by the sensor";
        case UsbErrorCode::Io: return "USB input/output error";
        case UsbErrorCode::Closed: return "sensor closed";
    }
    return "unknown USB error";
}

namespace {

using SteadyClock = std::chrono::steady_clock;

std::string ids_text(std::uint16_t vendor_id, std::uint16_t product_id) {
    char b[16];
    std::snprintf(b, sizeof b, "%04x:%04x", vendor_id, product_id);
    return b;
}

std::string node_text(libusb_device* device) {
    char b[48];
    std::snprintf(b, sizeof b, "/dev/bus/usb/%03u/%03u", libusb_get_bus_number(device), libusb_get_device_address(device));
    return b;
}

// A libusb failure as the error an integrator can act on.
UsbError libusb_failure(int r, const std::string& what) {
    const std::string detail = std::string(" (") + libusb_error_name(r) + ")";
    switch (r) {
        case LIBUSB_ERROR_ACCESS:
            return {UsbErrorCode::PermissionDenied,
                    what + ": permission denied" + detail +
                        ": give your user read-write access to the device node (the udev rule in docs/usb.md) or run as root"};
        case LIBUSB_ERROR_BUSY:
            return {UsbErrorCode::Busy,
                    what + ": the interface is claimed by another program or another UsbSensor" + detail + ": close that one first"};
        case LIBUSB_ERROR_NO_DEVICE: return {UsbErrorCode::Gone, what + ": the device left the bus" + detail + ": plug it in again"};
        case LIBUSB_ERROR_NOT_FOUND: return {UsbErrorCode::NotFound, what + ": not found" + detail + ": check the cable and the ids"};
        default:
            return {UsbErrorCode::Io, what + ": " + libusb_strerror(r) + detail + ": unplug and replug the sensor, then open it again"};
    }
}

std::string read_string(libusb_device_handle* handle, std::uint8_t index) {
    unsigned char text[256];
    const int n = libusb_get_string_descriptor_ascii(handle, index, text, sizeof text);
    return n > 0 ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(n)) : std::string();
}

struct Candidate {
    UsbSensorInfo info;
    libusb_device_handle* handle = nullptr;  // open, strings read
};

// The sensors with the ids; with `keep_open` the one wanted stays open (`wanted` empty: the first).
// Throws UsbError when none can be used.
Candidate find_sensor(libusb_context* ctx, std::uint16_t vendor_id, std::uint16_t product_id, const std::string& wanted,
                      std::vector<UsbSensorInfo>* all) {
    libusb_device** list = nullptr;
    const ssize_t count = libusb_get_device_list(ctx, &list);
    if (count < 0) throw libusb_failure(static_cast<int>(count), "listing the USB devices");
    std::optional<UsbError> first_failure;
    std::string seen;
    Candidate found;
    for (ssize_t i = 0; i < count && found.handle == nullptr; ++i) {
        libusb_device_descriptor d{};
        if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != vendor_id || d.idProduct != product_id) continue;
        UsbSensorInfo info{d.idVendor, d.idProduct, libusb_get_bus_number(list[i]), libusb_get_device_address(list[i]), {}, {}, {}, {}};
        libusb_device_handle* handle = nullptr;
        const int r = libusb_open(list[i], &handle);
        if (r != 0) {
            const UsbError e = libusb_failure(r, "opening the sensor at " + node_text(list[i]));
            info.problem = e.what();
            if (!first_failure) first_failure = e;
            if (all) all->push_back(info);
            continue;
        }
        info.serial = read_string(handle, d.iSerialNumber);
        info.manufacturer = read_string(handle, d.iManufacturer);
        info.product = read_string(handle, d.iProduct);
        if (all) all->push_back(info);
        seen += (seen.empty() ? "" : ", ") + (info.serial.empty() ? std::string("(no serial)") : info.serial);
        if (all == nullptr && (wanted.empty() || info.serial == wanted)) {
            found = {info, handle};
        } else {
            libusb_close(handle);
        }
    }
    libusb_free_device_list(list, 1);
    if (all != nullptr || found.handle != nullptr) return found;
    if (first_failure && wanted.empty()) throw *first_failure;
    const std::string which = "no SLV sensor (" + ids_text(vendor_id, product_id) + ")" + (wanted.empty() ? "" : " with serial " + wanted);
    if (first_failure) throw UsbError(first_failure->code(), which + " could be opened; " + first_failure->what());
    throw UsbError(UsbErrorCode::NotFound, which + " on the bus" + (seen.empty() ? "" : " (serials seen: " + seen + ")") +
                                               ": check the cable and power, and the serial on the sensor's label");
}

struct LibusbContext {
    libusb_context* ctx = nullptr;
    LibusbContext() {
        const int r = libusb_init(&ctx);
        if (r != 0) throw libusb_failure(r, "starting libusb");
    }
    ~LibusbContext() {
        if (ctx) libusb_exit(ctx);
    }
};

std::string hid_text(hid_device* hid) {
    const wchar_t* w = hid ? hid_error(hid) : nullptr;
    if (!w) return "unknown hidapi error";
    std::string out;
    for (; *w; ++w) out += *w < 128 ? static_cast<char>(*w) : '?';
    return out;
}

std::string reply_problem(const protocol::Reply& r) {
    std::string text = std::string(describe(r.status));
    if (r.status == protocol::ReplyStatus::BadPayload) text += std::string(" (") + describe(r.problem) + ")";
    if (r.upload != protocol::UploadStatus::Ok) text += std::string(" (") + describe(r.upload) + ")";
    if (r.reason_length > 0) text += ": " + std::string(r.reason, r.reason_length);
    return text;
}

}  // namespace

std::vector<UsbSensorInfo> enumerate_usb_sensors(std::uint16_t vendor_id, std::uint16_t product_id) {
    LibusbContext context;
    std::vector<UsbSensorInfo> all;
    (void)find_sensor(context.ctx, vendor_id, product_id, {}, &all);
    return all;
}

struct UsbSensor::Impl {
    UsbSensorOptions options;
    UsbSensorCallbacks callbacks;

    // The connection: touched by the constructor, then only by the event thread (hid under hid_mutex).
    libusb_context* ctx = nullptr;
    libusb_device_handle* handle = nullptr;
    std::vector<libusb_transfer*> transfers;
    std::vector<std::vector<unsigned char>> buffers;
    int in_flight = 0;
    bool gone = false;

    mutable std::mutex hid_mutex;  // hid, writer, command sequence
    hid_device* hid = nullptr;
    device::CommandWriter writer;
    std::uint32_t sync_sequence = 0;
    std::atomic<std::uint64_t> commands{0};
    std::atomic<std::uint64_t> stale_replies{0};

    mutable std::mutex state_mutex;  // info, snapshot, mapper
    UsbSensorInfo info;
    UsbSensorCounters snapshot{};
    clock::DeviceClockMapper mapper;

    std::unique_ptr<device::StreamDecoder> decoder = std::make_unique<device::StreamDecoder>();
    std::uint64_t garbage_seen = 0;
    UsbStreamTracker tracker;
    UsbSensorCounters counts{};

    std::atomic<std::uint8_t> streams{0};
    std::atomic<bool> silence_restart{false};  // set by start_streaming: the silence is counted from then
    std::atomic<bool> stopping{false};
    std::atomic<bool> is_connected{false};
    std::atomic<bool> closed{false};
    SteadyClock::time_point last_bytes = SteadyClock::now();
    bool silent_reported = false;
    std::thread thread;

    // ---- connection ----------------------------------------------------------------------------

    void connect(const std::string& serial) {
        libusb_context* c = nullptr;
        int r = libusb_init(&c);
        if (r != 0) throw libusb_failure(r, "starting libusb");
        Candidate found;
        try {
            found = find_sensor(c, options.vendor_id, options.product_id, serial, nullptr);
        } catch (...) {
            libusb_exit(c);
            throw;
        }
        const std::string where = "the sensor " + found.info.serial;
        r = libusb_claim_interface(found.handle, kStreamInterface);
        if (r != 0) {
            libusb_close(found.handle);
            libusb_exit(c);
            throw libusb_failure(r, "claiming the stream interface of " + where);
        }
        hid_device* h = open_hid(found.info);
        if (h == nullptr) {
            libusb_release_interface(found.handle, kStreamInterface);
            libusb_close(found.handle);
            libusb_exit(c);
            throw UsbError(UsbErrorCode::Busy, "opening the HID control interface of " + where +
                                                   " failed: another program may hold it (close it), or the device left the bus");
        }
        ctx = c;
        handle = found.handle;
        gone = false;
        {
            std::lock_guard lock(hid_mutex);
            hid = h;
        }
        std::lock_guard lock(state_mutex);
        info = found.info;
    }

    hid_device* open_hid(const UsbSensorInfo& sensor) {
        hid_device_info* list = hid_enumerate(options.vendor_id, options.product_id);
        std::string path;
        for (hid_device_info* d = list; d != nullptr; d = d->next) {
            if (d->interface_number != kHidInterface || d->serial_number == nullptr) continue;
            std::string s;
            for (const wchar_t* w = d->serial_number; *w; ++w) s += static_cast<char>(*w);
            if (s == sensor.serial) {
                path = d->path;
                break;
            }
        }
        hid_free_enumeration(list);
        return path.empty() ? nullptr : hid_open_path(path.c_str());
    }

    void start_transfers() {
        const int n = std::max(1, options.transfers_in_flight);
        const int size = std::max(64, options.transfer_bytes / 64 * 64);
        buffers.assign(static_cast<std::size_t>(n), std::vector<unsigned char>(static_cast<std::size_t>(size)));
        for (int i = 0; i < n; ++i) {
            libusb_transfer* t = libusb_alloc_transfer(0);
            if (t == nullptr) throw UsbError(UsbErrorCode::Io, "allocating a libusb transfer failed: out of memory");
            libusb_fill_bulk_transfer(t, handle, kStreamInEndpoint, buffers[static_cast<std::size_t>(i)].data(), size, &Impl::on_transfer,
                                      this, 0);
            transfers.push_back(t);
        }
        for (libusb_transfer* t : transfers) {
            const int r = libusb_submit_transfer(t);
            if (r != 0) throw libusb_failure(r, "submitting the stream's bulk transfers");
            ++in_flight;
        }
    }

    // Everything of the connection released; only with no transfer in flight.
    void teardown() {
        for (libusb_transfer* t : transfers) libusb_free_transfer(t);
        transfers.clear();
        if (handle) {
            libusb_release_interface(handle, kStreamInterface);
            libusb_close(handle);
            handle = nullptr;
        }
        if (ctx) {
            libusb_exit(ctx);
            ctx = nullptr;
        }
        std::lock_guard lock(hid_mutex);
        if (hid) {
            hid_close(hid);
            hid = nullptr;
        }
    }

    // ---- the stream (event thread) -------------------------------------------------------------

    static void LIBUSB_CALL on_transfer(libusb_transfer* t) { static_cast<Impl*>(t->user_data)->transfer_done(t); }

    void transfer_done(libusb_transfer* t) {
        --in_flight;
        switch (t->status) {
            case LIBUSB_TRANSFER_COMPLETED:
                ++counts.transfers_completed;
                if (t->actual_length > 0) {
                    stream_bytes(std::span<const std::uint8_t>(t->buffer, static_cast<std::size_t>(t->actual_length)));
                }
                break;
            case LIBUSB_TRANSFER_NO_DEVICE: gone = true; return;
            case LIBUSB_TRANSFER_CANCELLED: return;
            default:
                ++counts.transfer_errors;
                emit({UsbEventKind::TransferError, tracker.epoch(), 1,
                      std::string("a bulk transfer ended with ") + libusb_error_name(t->status) +
                          ": resubmitted; if it repeats, check the cable (full-speed hubs, length) and the sensor's telemetry"});
                if (t->status == LIBUSB_TRANSFER_STALL) libusb_clear_halt(handle, kStreamInEndpoint);
                break;
        }
        if (stopping || gone) return;
        const int r = libusb_submit_transfer(t);
        if (r == 0) {
            ++in_flight;
        } else if (r == LIBUSB_ERROR_NO_DEVICE) {
            gone = true;
        } else {
            ++counts.transfer_errors;
            emit({UsbEventKind::TransferError, tracker.epoch(), 1, libusb_failure(r, "resubmitting a bulk transfer").what()});
        }
    }

    template <typename F, typename... A>
    void call(const F& f, A&&... a) {
        if (!f) return;
        try {
            f(std::forward<A>(a)...);
        } catch (...) {
            // A callback's exception must not end the event thread; it is the caller's bug to fix.
        }
    }

    void emit(const UsbEvent& e) { call(callbacks.on_event, e); }

    void stream_bytes(std::span<const std::uint8_t> bytes) {
        const std::int64_t now = navigation::dvl::host_realtime_us();
        last_bytes = SteadyClock::now();
        silent_reported = false;
        counts.bytes += bytes.size();
        call(callbacks.on_bytes, bytes, now);
        decoder->feed(bytes, now);
        deliver();
    }

    void deliver() {
        const device::DecoderCounters& c = decoder->counters();
        const std::uint64_t bad = c.bytes_skipped + c.packets_rejected + c.payloads_refused;
        if (bad > garbage_seen) {
            emit({UsbEventKind::Garbage, tracker.epoch(), bad - garbage_seen,
                  std::to_string(c.bytes_skipped) + " bytes skipped, " + std::to_string(c.packets_rejected) + " frames rejected, " +
                      std::to_string(c.payloads_refused) +
                      " payloads refused so far on this connection: the stream resynchronises by itself; if it goes on, check the "
                      "firmware's protocol version (device info) and the cable"});
            garbage_seen = bad;
        }
        std::vector<UsbEvent> events;
        std::vector<UsbFrame> frames;
        tracker.expect_profiles((streams & protocol::kStreamProfiles) != 0);
        for (device::Record& record : decoder->take()) {
            if (auto* f = std::get_if<device::FeatureRecord>(&record); f && !f->exposure_host_us) {
                std::lock_guard lock(state_mutex);
                f->exposure_host_us = mapper.to_host_us(f->packet.exposure_start_us);
            }
            tracker.on_record(record, events, frames);
            for (const UsbEvent& e : events) emit(e);
            events.clear();
            call(callbacks.on_record, record, tracker.epoch());
            for (const UsbFrame& f : frames) call(callbacks.on_frame, f);
            frames.clear();
        }
        publish();
    }

    void publish() {
        std::lock_guard lock(state_mutex);
        snapshot = counts;
        snapshot.decoder = decoder->counters();
        snapshot.tracker = tracker.counters();
    }

    void link_lost() {
        decoder->finish();
        deliver();
        std::vector<UsbFrame> frames;
        tracker.on_link_lost(frames);
        for (const UsbFrame& f : frames) call(callbacks.on_frame, f);
        decoder = std::make_unique<device::StreamDecoder>();
        garbage_seen = 0;
        ++counts.disconnections;
        publish();
    }

    void run() {
        int failures = 0;
        auto next_poll = SteadyClock::now();
        while (!stopping) {
            if (is_connected) {
                timeval tv{0, 50'000};
                libusb_handle_events_timeout_completed(ctx, &tv, nullptr);
                if (gone && in_flight == 0) {
                    is_connected = false;
                    link_lost();
                    teardown();
                    emit({UsbEventKind::Disconnected, tracker.epoch(), 0,
                          "the sensor " + info_copy().serial + " left the bus: its transfers ended with 'no device'; " +
                              (options.reconnect ? "waiting for it to come back (it resumes by itself)"
                                                 : "reconnection is off: open it again")});
                    next_poll = SteadyClock::now();
                    failures = 0;
                    continue;
                }
                if (silence_restart.exchange(false)) {
                    last_bytes = SteadyClock::now();
                    silent_reported = false;
                }
                const auto quiet = SteadyClock::now() - last_bytes;
                if (streams != 0 && !silent_reported && quiet > options.silence_timeout) {
                    silent_reported = true;
                    emit({UsbEventKind::LinkSilent, tracker.epoch(),
                          static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(quiet).count()),
                          "streaming is on but no bytes arrived for " +
                              std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(quiet).count()) +
                              " ms: the sensor may have stopped or lost power; check its telemetry, or stop and start streaming"});
                }
                continue;
            }
            if (!options.reconnect || SteadyClock::now() < next_poll) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
                continue;
            }
            next_poll = SteadyClock::now() + options.reconnect_poll;
            try {
                reconnect();
                failures = 0;
            } catch (const UsbError& e) {
                if (ctx || handle) {
                    drain_and_teardown();
                }
                if (e.code() != UsbErrorCode::NotFound && failures++ % 50 == 0) {
                    emit({UsbEventKind::ReconnectFailed, tracker.epoch(), static_cast<std::uint64_t>(failures),
                          std::string(e.what()) + " (still trying)"});
                }
            }
        }
        drain_and_teardown();
    }

    void reconnect() {
        connect(info_copy().serial);
        start_transfers();
        is_connected = true;
        last_bytes = SteadyClock::now();
        silent_reported = false;
        const std::uint8_t s = streams;
        if (s != 0) {
            protocol::Command c;
            c.type = protocol::CommandType::StartStreaming;
            c.start_streaming.streams = s;
            std::lock_guard lock(hid_mutex);
            const protocol::Reply r = exchange_locked(writer.frame(c), c.type);
            if (r.status != protocol::ReplyStatus::Ok) {
                throw UsbError(UsbErrorCode::Refused, "restarting the stream after reconnecting: " + reply_problem(r));
            }
        }
        ++counts.reconnections;
        publish();
        emit({UsbEventKind::Reconnected, tracker.epoch(), 0,
              "the sensor " + info_copy().serial + " is back: interfaces claimed, transfers resubmitted" +
                  (s != 0 ? ", streaming restarted" : "")});
    }

    // Cancels what is in flight, waits (at most 2 s) for the cancellations and releases it all.
    void drain_and_teardown() {
        if (ctx) {
            for (libusb_transfer* t : transfers) libusb_cancel_transfer(t);
            const auto deadline = SteadyClock::now() + std::chrono::seconds(2);
            while (in_flight > 0 && SteadyClock::now() < deadline) {
                timeval tv{0, 20'000};
                libusb_handle_events_timeout_completed(ctx, &tv, nullptr);
            }
            if (in_flight > 0) {
                // Not freed: libusb still owns them (a device that never ends its transfers).
                transfers.clear();
            }
        }
        is_connected = false;
        in_flight = 0;
        teardown();
    }

    UsbSensorInfo info_copy() const {
        std::lock_guard lock(state_mutex);
        return info;
    }

    // ---- commands (any thread, hid_mutex held) -------------------------------------------------

    protocol::Reply exchange_locked(const std::vector<std::uint8_t>& frame, protocol::CommandType type) {
        const std::string name = describe(type);
        if (closed) throw UsbError(UsbErrorCode::Closed, "command " + name + ": the sensor is closed: open it again");
        if (hid == nullptr) {
            throw UsbError(UsbErrorCode::Gone,
                           "command " + name + ": the sensor is disconnected: wait for the Reconnected event and retry");
        }
        for (const HidReport& report : frame_to_reports(frame)) {
            unsigned char out[1 + kHidReportBytes];
            out[0] = 0;  // no report ids: hidapi's report number 0
            std::copy(report.begin(), report.end(), out + 1);
            if (hid_write(hid, out, sizeof out) < 0) {
                throw UsbError(UsbErrorCode::Gone, "command " + name + ": writing its HID report failed (" + hid_text(hid) +
                                                       "): the sensor is probably unplugged; wait for Reconnected and retry");
            }
        }
        ++commands;
        auto parser = std::make_unique<protocol::PacketParser>();
        const std::uint8_t wanted = protocol::reply_type(type);
        const auto deadline = SteadyClock::now() + options.command_timeout;
        std::optional<protocol::Reply> reply;
        protocol::PayloadProblem problem = protocol::PayloadProblem::None;
        while (!reply && problem == protocol::PayloadProblem::None) {
            // Rounded up: a wait that ends a fraction of a millisecond early is not yet the deadline.
            const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - SteadyClock::now()).count();
            if (left <= 0) {
                throw UsbError(UsbErrorCode::Timeout, "command " + name + ": no reply within " +
                                                          std::to_string(options.command_timeout.count()) +
                                                          " ms: the sensor is not answering; check that it runs its firmware, or raise "
                                                          "command_timeout");
            }
            unsigned char in[kHidReportBytes];
            const int n = hid_read_timeout(hid, in, sizeof in, static_cast<int>(left));
            if (n < 0) {
                throw UsbError(UsbErrorCode::Gone, "command " + name + ": reading its reply failed (" + hid_text(hid) +
                                                       "): the sensor is probably unplugged; wait for Reconnected and retry");
            }
            if (n == 0) continue;
            std::span<const std::uint8_t> bytes;
            if (report_bytes(std::span<const std::uint8_t>(in, static_cast<std::size_t>(n)), bytes) != HidReportStatus::Ok) continue;
            parser->feed(bytes, [&](const protocol::Packet& p) {
                if (reply || p.header.type != wanted) {
                    ++stale_replies;
                    return;
                }
                protocol::Reply r;
                problem = protocol::decode_reply(p.header.type, p.payload, r);
                if (problem == protocol::PayloadProblem::None) reply = r;
            });
        }
        if (!reply) {
            throw UsbError(UsbErrorCode::BadReply,
                           "command " + name + ": its reply does not decode (" + describe(problem) +
                               "): the firmware may speak another protocol version; update the SDK or the firmware");
        }
        return *reply;
    }

    protocol::Reply command(const protocol::Command& c) {
        std::lock_guard lock(hid_mutex);
        const protocol::Reply r = exchange_locked(writer.frame(c), c.type);
        if (r.status != protocol::ReplyStatus::Ok) {
            throw UsbError(UsbErrorCode::Refused, std::string("command ") + describe(c.type) + ": " + reply_problem(r));
        }
        return r;
    }
};

UsbSensor::UsbSensor(UsbSensorOptions options, UsbSensorCallbacks callbacks) : impl_(std::make_unique<Impl>()) {
    impl_->options = std::move(options);
    impl_->callbacks = std::move(callbacks);
    if (hid_init() != 0) throw UsbError(UsbErrorCode::Io, "starting hidapi failed: is libusb usable on this machine?");
    impl_->connect(impl_->options.serial);
    try {
        impl_->start_transfers();
    } catch (...) {
        impl_->drain_and_teardown();
        throw;
    }
    impl_->is_connected = true;
    impl_->thread = std::thread([this] { impl_->run(); });
}

UsbSensor::~UsbSensor() { close(); }

void UsbSensor::close() {
    if (!impl_ || impl_->closed.exchange(true)) return;
    impl_->stopping = true;
    if (impl_->thread.joinable()) impl_->thread.join();
}

UsbSensorInfo UsbSensor::info() const { return impl_->info_copy(); }
bool UsbSensor::connected() const { return impl_->is_connected; }

UsbSensorCounters UsbSensor::counters() const {
    std::lock_guard lock(impl_->state_mutex);
    UsbSensorCounters c = impl_->snapshot;
    c.commands = impl_->commands;
    c.stale_replies = impl_->stale_replies;
    return c;
}

protocol::Reply UsbSensor::command(const protocol::Command& command) { return impl_->command(command); }

protocol::Reply UsbSensor::send_frame(std::span<const std::uint8_t> frame) {
    // The framing's header: sync, length, type at byte 3 (as upload_table reads it).
    if (frame.size() < 4 || !protocol::is_known_command(frame[3])) {
        throw UsbError(UsbErrorCode::BadReply, "sending a frame of " + std::to_string(frame.size()) +
                                                   " bytes: it is not a command frame; encode it with CommandWriter");
    }
    std::lock_guard lock(impl_->hid_mutex);
    return impl_->exchange_locked(std::vector<std::uint8_t>(frame.begin(), frame.end()), static_cast<protocol::CommandType>(frame[3]));
}

protocol::DeviceInfo UsbSensor::device_info() {
    protocol::Command c;
    c.type = protocol::CommandType::GetDeviceInfo;
    return command(c).device_info;
}

std::uint32_t UsbSensor::get_setting(std::uint8_t id) {
    protocol::Command c;
    c.type = protocol::CommandType::GetSetting;
    c.get_setting.id = id;
    return command(c).setting.value;
}

std::uint32_t UsbSensor::set_setting(std::uint8_t id, std::uint32_t value) {
    protocol::Command c;
    c.type = protocol::CommandType::SetSetting;
    c.set_setting = {id, value};
    return command(c).setting.value;
}

protocol::AllSettings UsbSensor::get_all_settings() {
    protocol::Command c;
    c.type = protocol::CommandType::GetAllSettings;
    return command(c).all_settings;
}

protocol::UploadProgress UsbSensor::upload_table(int laser, std::span<const std::uint8_t> table, std::size_t chunk_bytes) {
    std::lock_guard lock(impl_->hid_mutex);
    protocol::UploadProgress progress;
    for (const std::vector<std::uint8_t>& frame : impl_->writer.table_upload(laser, table, chunk_bytes)) {
        const auto type = static_cast<protocol::CommandType>(frame[3]);
        const protocol::Reply r = impl_->exchange_locked(frame, type);
        if (r.status != protocol::ReplyStatus::Ok) {
            throw UsbError(UsbErrorCode::Refused, std::string("table upload, ") + describe(type) + " at " +
                                                      std::to_string(r.upload_progress.received) + " bytes: " + reply_problem(r));
        }
        progress = r.upload_progress;
    }
    return progress;
}

std::uint8_t UsbSensor::start_streaming(std::uint8_t streams) {
    protocol::Command c;
    c.type = protocol::CommandType::StartStreaming;
    c.start_streaming.streams = streams;
    // Set before the command: the first packets may arrive before its reply.
    const std::uint8_t before = impl_->streams.exchange(streams);
    impl_->silence_restart = true;
    try {
        const protocol::Reply r = command(c);
        impl_->streams = r.streaming.streams;
        return r.streaming.streams;
    } catch (...) {
        impl_->streams = before;
        throw;
    }
}

void UsbSensor::stop_streaming() {
    protocol::Command c;
    c.type = protocol::CommandType::StopStreaming;
    (void)command(c);
    impl_->streams = 0;
}

clock::SyncResult UsbSensor::time_sync() {
    protocol::Command c;
    c.type = protocol::CommandType::TimeSync;
    std::lock_guard lock(impl_->hid_mutex);
    c.time_sync.host_sequence = impl_->sync_sequence++;
    const std::int64_t sent = navigation::dvl::host_realtime_us();
    const protocol::Reply r = impl_->exchange_locked(impl_->writer.frame(c), c.type);
    const std::int64_t received = navigation::dvl::host_realtime_us();
    if (r.status != protocol::ReplyStatus::Ok) throw UsbError(UsbErrorCode::Refused, "time sync: " + reply_problem(r));
    if (r.time_sync.host_sequence != c.time_sync.host_sequence) {
        throw UsbError(UsbErrorCode::BadReply, "time sync: the reply echoes exchange " + std::to_string(r.time_sync.host_sequence) +
                                                   ", not " + std::to_string(c.time_sync.host_sequence) + ": retry");
    }
    std::lock_guard state(impl_->state_mutex);
    return impl_->mapper.add({sent, r.time_sync.device_receive_us, r.time_sync.device_reply_us, received});
}

clock::ClockEstimate UsbSensor::clock_estimate() const {
    std::lock_guard lock(impl_->state_mutex);
    return impl_->mapper.estimate();
}

}  // namespace slv::transport
