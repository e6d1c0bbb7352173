#include "usb_emulator.hpp"

// glib and umockdev first: their headers are C.
#include <glib.h>
#include <umockdev.h>

#include <linux/ioctl.h>  // before usbdevice_fs.h (usb-testing.md's pitfall)
#include <linux/usbdevice_fs.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <stdexcept>

#include "slv/protocol/command_dispatcher.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/transport/usb_descriptors.hpp"
#include "slv/transport/usb_hid_reports.hpp"

namespace slv::test {

using namespace slv::transport;

std::vector<SourceFrame> golden_source_frames(const std::string& golden_dir) {
    const std::string path = golden_dir + "/protocol/stream_linear.bin";
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto parser = std::make_unique<protocol::PacketParser>();
    std::vector<SourceFrame> frames;
    bool bad = false;
    parser->feed(std::span<const std::uint8_t>(bytes), [&](const protocol::Packet& p) {
        if (p.header.type == static_cast<std::uint8_t>(protocol::PacketType::Feature)) {
            frames.emplace_back();
            bad |= protocol::decode_feature_payload(p.payload, frames.back().feature).status != protocol::PayloadStatus::Ok;
        } else if (p.header.type == static_cast<std::uint8_t>(protocol::PacketType::Profile) && !frames.empty()) {
            protocol::ProfilePacket profile;
            bad |= protocol::decode_profile_payload(p.payload, profile).status != protocol::PayloadStatus::Ok;
            frames.back().profiles[profile.laser & 1] = profile;
        }
    });
    if (bad || frames.size() != 5) throw std::runtime_error(path + ": not the golden stream of 5 frames");
    return frames;
}

namespace {

using Clock = std::chrono::steady_clock;

struct Urb {
    UMockdevIoctlData* data = nullptr;  // the client's usbdevfs_urb (ref held while in flight)
    unsigned char type = 0;
    unsigned char endpoint = 0;
    int status = 0;         // to report at reap
    int actual_length = 0;  // for control: data bytes after the setup packet
    bool ready = false;
};

struct ClientState {
    std::uint32_t plug = 0;  // the plug it was opened in
    std::deque<Urb> urbs;    // in submission order
};

// Bytes of the bulk IN stream not yet handed out, with the packets they belong to.
struct QueuedPacket {
    SentPacket packet;
    std::vector<std::uint8_t> frame;
    std::size_t taken = 0;
    bool logged = true;  // false: injected garbage, not a packet
};

}  // namespace

struct UsbSensorEmulator::State {
    UMockdevTestbed* testbed = nullptr;
    UMockdevIoctlBase* handler = nullptr;
    EmulatorConfig config;

    mutable std::mutex mutex;
    std::uint32_t plug = 0;  // current plug number (0 before the first)
    bool present = false;
    int devnum = 1;
    std::map<UMockdevIoctlClient*, ClientState> clients;
    UMockdevIoctlClient* claimed[2] = {nullptr, nullptr};

    // The device.
    std::uint32_t stream_sequence = 0;
    std::uint32_t hid_sequence = 0;
    std::uint32_t frames_produced = 0;
    Clock::time_point stream_start{};
    std::deque<QueuedPacket> stream;
    std::vector<SentPacket> sent;
    std::deque<HidReport> hid_in;
    std::unique_ptr<protocol::PacketParser> hid_parser = std::make_unique<protocol::PacketParser>();
    std::unique_ptr<protocol::TableReceiver> receiver = std::make_unique<protocol::TableReceiver>();
    std::unique_ptr<triangulation::CompactSheetTable> tables[2] = {std::make_unique<triangulation::CompactSheetTable>(),
                                                                   std::make_unique<triangulation::CompactSheetTable>()};
    protocol::DeviceState device{};
    Clock::time_point boot = Clock::now();
    std::size_t commands = 0;
    std::size_t unknown_ioctls = 0;
    std::size_t reaps = 0;
    bool stalled = false;
    bool commands_ignored = false;

    std::string dev_node() const {
        char path[64];
        std::snprintf(path, sizeof path, "/dev/bus/usb/001/%03d", devnum);
        return path;
    }

    static std::uint64_t device_now(void* context) {
        const auto* s = static_cast<const State*>(context);
        return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - s->boot).count());
    }

    void reset_device() {
        stream_sequence = 0;
        hid_sequence = 0;
        frames_produced = 0;
        stream.clear();
        hid_in.clear();
        hid_parser->reset();
        boot = Clock::now();
        device = protocol::DeviceState{};
        device.info.serial_length = protocol::set_text(device.info.serial, protocol::kMaxSerialBytes, config.serial.c_str());
        device.info.firmware_major = 1;
        device.info.firmware_minor = 2;
        device.info.firmware_patch = 3;
        device.info.protocol_version = protocol::kProtocolVersion;
        device.info.build_id_length = protocol::set_text(device.info.build_id, protocol::kMaxBuildIdBytes, "usb-emulator");
        device.receiver = receiver.get();
        device.tables[0] = tables[0].get();
        device.tables[1] = tables[1].get();
        device.now_us = &State::device_now;
        device.clock_context = this;
    }

    void queue_packet(std::uint8_t type, std::span<const std::uint8_t> payload) {
        QueuedPacket q;
        q.frame.resize(protocol::kFrameOverhead + payload.size());
        const std::uint32_t seq = stream_sequence++;
        const protocol::EncodeResult r = protocol::encode_frame(type, seq, payload, q.frame);
        if (r.error != protocol::FrameError::None) throw std::logic_error("emulator: cannot frame a packet");
        q.packet = SentPacket{plug - 1, seq, type, std::vector<std::uint8_t>(payload.begin(), payload.end())};
        stream.push_back(std::move(q));
    }

    // Frames due since streaming started, encoded with the shared encoders.
    void produce() {
        if (device.streams == 0 || config.frames.empty()) return;
        const double elapsed = std::chrono::duration<double>(Clock::now() - stream_start).count();
        auto due = static_cast<std::uint32_t>(elapsed * config.frames_per_second) + 1;
        if (config.max_frames != 0) due = std::min(due, config.max_frames);
        std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
        while (frames_produced < due) {
            const std::uint32_t k = frames_produced++;
            SourceFrame f = config.frames[k % config.frames.size()];
            f.feature.frame_sequence = k;
            f.feature.exposure_start_us = 1'000'000ULL + 11'111ULL * k;
            if (device.streams & protocol::kStreamFeatures) {
                const protocol::PayloadResult e = protocol::encode_feature_payload(f.feature, payload);
                if (e.status != protocol::PayloadStatus::Ok) throw std::logic_error("emulator: feature packet");
                queue_packet(static_cast<std::uint8_t>(protocol::PacketType::Feature), std::span(payload).first(e.size));
            }
            if (device.streams & protocol::kStreamProfiles) {
                for (protocol::ProfilePacket& p : f.profiles) {
                    p.frame_sequence = k;
                    const protocol::PayloadResult e = protocol::encode_profile_payload(p, payload);
                    if (e.status != protocol::PayloadStatus::Ok) throw std::logic_error("emulator: profile packet");
                    queue_packet(static_cast<std::uint8_t>(protocol::PacketType::Profile), std::span(payload).first(e.size));
                }
            }
        }
    }

    // Up to `capacity` stream bytes into `out`; packets handed out whole are logged as sent.
    int take_stream(std::uint8_t* out, int capacity) {
        if (stalled) return 0;
        produce();
        int n = 0;
        while (n < capacity && !stream.empty()) {
            QueuedPacket& q = stream.front();
            const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(capacity - n), q.frame.size() - q.taken);
            std::memcpy(out + n, q.frame.data() + q.taken, k);
            q.taken += k;
            n += static_cast<int>(k);
            if (q.taken == q.frame.size()) {
                if (q.logged) sent.push_back(std::move(q.packet));
                stream.pop_front();
            }
        }
        return n;
    }

    // A command frame's bytes from the host (HID output report or bulk OUT): replies go to HID IN.
    void command_bytes(std::span<const std::uint8_t> bytes) {
        if (commands_ignored) return;
        hid_parser->feed(bytes, [&](const protocol::Packet& p) {
            std::uint8_t reply[protocol::kMaxReplyPayload];
            std::uint8_t reply_type = 0;
            const bool was_streaming = device.streams != 0;
            const std::size_t n = protocol::handle_packet(p.header.type, p.payload, device_now(this), device, reply, reply_type);
            ++commands;
            if (!was_streaming && device.streams != 0) {
                stream_start = Clock::now();
                frames_produced = 0;
            }
            if (reply_type == 0) return;
            std::vector<std::uint8_t> frame(protocol::kFrameOverhead + n);
            const protocol::EncodeResult r = protocol::encode_frame(reply_type, hid_sequence++, std::span(reply, n), frame);
            if (r.error != protocol::FrameError::None) return;
            for (const HidReport& report : frame_to_reports(frame)) hid_in.push_back(report);
        });
    }

    // A control transfer's answer: data bytes into `data` (IN) or taken from it (OUT); false: stall.
    bool control(const std::uint8_t* setup, std::uint8_t* data, int& length) {
        const std::uint8_t request_type = setup[0];
        const std::uint8_t request = setup[1];
        const std::uint16_t value = static_cast<std::uint16_t>(setup[2] | setup[3] << 8);
        const std::uint16_t w_length = static_cast<std::uint16_t>(setup[6] | setup[7] << 8);
        auto reply = [&](const std::uint8_t* bytes, std::size_t size) {
            length = static_cast<int>(std::min<std::size_t>(size, w_length));
            std::memcpy(data, bytes, static_cast<std::size_t>(length));
            return true;
        };
        length = 0;
        if ((request_type == 0x80 || request_type == 0x81) && request == 0x06) {  // GET_DESCRIPTOR
            const std::uint8_t type = value >> 8;
            const std::uint8_t index = value & 0xFF;
            if (type == 0x01) return reply(kDeviceDescriptor.data(), kDeviceDescriptor.size());
            if (type == 0x02) return reply(kConfigurationDescriptor.data(), kConfigurationDescriptor.size());
            if (type == 0x22) return reply(kHidReportDescriptor.data(), kHidReportDescriptor.size());
            if (type == 0x21) return reply(kConfigurationDescriptor.data() + 18, 9);
            if (type == 0x03) {
                std::uint8_t s[2 + 2 * 64] = {};
                std::string_view text;
                if (index == 0) {
                    const std::uint8_t langs[4] = {4, 0x03, kLanguageEnUs & 0xFF, kLanguageEnUs >> 8};
                    return reply(langs, 4);
                }
                if (index == kManufacturerString)
                    text = kManufacturerText;
                else if (index == kProductString)
                    text = kProductText;
                else if (index == kSerialString)
                    text = config.serial;
                else if (index == kHidInterfaceString)
                    text = kHidInterfaceText;
                else if (index == kStreamInterfaceString)
                    text = kStreamInterfaceText;
                else
                    return false;
                const std::size_t n = std::min<std::size_t>(text.size(), 64);
                s[0] = static_cast<std::uint8_t>(2 + 2 * n);
                s[1] = 0x03;
                for (std::size_t i = 0; i < n; ++i) s[2 + 2 * i] = static_cast<std::uint8_t>(text[i]);
                return reply(s, s[0]);
            }
            return false;
        }
        if (request_type == 0x21 && request == 0x09) {  // HID SET_REPORT: an output report by control
            std::span<const std::uint8_t> bytes;
            if (report_bytes(std::span<const std::uint8_t>(data, w_length), bytes) == HidReportStatus::Ok) command_bytes(bytes);
            length = w_length;
            return true;
        }
        if (request_type == 0x21 && request == 0x0A) return true;                                                // SET_IDLE
        if ((request_type & 0x60) == 0 && (request == 0x09 || request == 0x0B || request == 0x01)) return true;  // config, alt, clear
        return false;
    }
};

namespace {

using State = UsbSensorEmulator::State;

void complete(UMockdevIoctlClient* client, int result, int error) { umockdev_ioctl_client_complete(client, result, error); }

gboolean on_submit(State& s, ClientState& c, UMockdevIoctlClient* client, UMockdevIoctlData* arg) {
    UMockdevIoctlData* urb_data = umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), nullptr);
    auto* urb = reinterpret_cast<usbdevfs_urb*>(urb_data->data);
    UMockdevIoctlData* buffer = umockdev_ioctl_data_resolve(urb_data, G_STRUCT_OFFSET(usbdevfs_urb, buffer), urb->buffer_length, nullptr);
    Urb u{urb_data, urb->type, urb->endpoint, 0, 0, false};
    auto* bytes = buffer->data;
    if (urb->type == USBDEVFS_URB_TYPE_CONTROL) {
        int length = 0;
        const bool ok = urb->buffer_length >= 8 && s.control(bytes, bytes + 8, length);
        u.status = ok ? 0 : -EPIPE;
        u.actual_length = ok ? length : 0;
        u.ready = true;
    } else if (urb->endpoint == kHidOutEndpoint) {
        std::span<const std::uint8_t> frame_bytes;
        if (report_bytes(std::span<const std::uint8_t>(bytes, urb->buffer_length), frame_bytes) == HidReportStatus::Ok) {
            s.command_bytes(frame_bytes);
        }
        u.actual_length = urb->buffer_length;
        u.ready = true;
    } else if (urb->endpoint == kStreamOutEndpoint) {
        s.command_bytes(std::span<const std::uint8_t>(bytes, urb->buffer_length));
        u.actual_length = urb->buffer_length;
        u.ready = true;
    }
    g_object_unref(buffer);
    c.urbs.push_back(u);
    complete(client, 0, 0);
    return TRUE;
}

// The oldest URB of `c` that can complete now: IN URBs take what the device has queued.
gboolean on_reap(State& s, ClientState& c, UMockdevIoctlClient* client, UMockdevIoctlData* arg) {
    ++s.reaps;
    const bool gone = c.plug != s.plug || !s.present;
    for (auto it = c.urbs.begin(); it != c.urbs.end(); ++it) {
        Urb& u = *it;
        auto* urb = reinterpret_cast<usbdevfs_urb*>(u.data->data);
        if (gone) {
            u.status = -ENODEV;
            u.actual_length = 0;
        } else if (!u.ready && u.endpoint == kStreamInEndpoint) {
            const int n = s.take_stream(static_cast<std::uint8_t*>(urb->buffer), urb->buffer_length);
            if (n == 0) continue;
            u.actual_length = n;
        } else if (!u.ready && u.endpoint == kHidInEndpoint) {
            if (s.hid_in.empty()) continue;
            const HidReport r = s.hid_in.front();
            s.hid_in.pop_front();
            const int n = std::min<int>(urb->buffer_length, static_cast<int>(r.size()));
            std::memcpy(urb->buffer, r.data(), static_cast<std::size_t>(n));
            u.actual_length = n;
        } else if (!u.ready) {
            continue;
        }
        urb->status = u.status;
        urb->actual_length = u.actual_length;
        UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), nullptr);
        umockdev_ioctl_data_set_ptr(ptr, 0, u.data);
        g_object_unref(ptr);
        g_object_unref(u.data);
        c.urbs.erase(it);
        complete(client, 0, 0);
        return TRUE;
    }
    complete(client, -1, gone ? ENODEV : EAGAIN);
    return TRUE;
}

gboolean handle_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer user) {
    State& s = *static_cast<State*>(user);
    std::lock_guard lock(s.mutex);
    auto [it, fresh] = s.clients.try_emplace(client);
    ClientState& c = it->second;
    if (fresh) c.plug = s.plug;
    const bool gone = c.plug != s.plug || !s.present;
    const gulong request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);

    if (request == USBDEVFS_REAPURB || request == USBDEVFS_REAPURBNDELAY) return on_reap(s, c, client, arg);
    if (gone) {
        if (std::getenv("SLV_USB_DEBUG"))
            std::fprintf(stderr, "emulator: gone client %p (plug %u of %u) request %lx\n", (void*)client, c.plug, s.plug, request);
        complete(client, -1, ENODEV);
        return TRUE;
    }
    switch (request) {
        case USBDEVFS_GET_CAPABILITIES: {
            UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(guint32), nullptr);
            *reinterpret_cast<guint32*>(d->data) = USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM;
            g_object_unref(d);
            complete(client, 0, 0);
            return TRUE;
        }
        case USBDEVFS_CLAIMINTERFACE:
        case USBDEVFS_RELEASEINTERFACE: {
            // The argument is a pointer to the interface number: resolved into our copy.
            UMockdevIoctlData* number = umockdev_ioctl_data_resolve(arg, 0, sizeof(unsigned), nullptr);
            const unsigned interface = *reinterpret_cast<const unsigned*>(number->data);
            g_object_unref(number);
            if (interface > 1) {
                complete(client, -1, EINVAL);
                return TRUE;
            }
            if (request == USBDEVFS_CLAIMINTERFACE) {
                if (s.claimed[interface] != nullptr && s.claimed[interface] != client) {
                    complete(client, -1, EBUSY);  // another handle has it: as usbfs answers
                    return TRUE;
                }
                s.claimed[interface] = client;
            } else if (s.claimed[interface] == client) {
                s.claimed[interface] = nullptr;
            }
            complete(client, 0, 0);
            return TRUE;
        }
        case USBDEVFS_SUBMITURB: return on_submit(s, c, client, arg);
        case USBDEVFS_DISCARDURB: {
            const gulong addr = reinterpret_cast<gulong>(*reinterpret_cast<void**>(arg->data));
            for (Urb& u : c.urbs) {
                if (u.data->client_addr == addr) {
                    u.status = -ENOENT;
                    u.actual_length = 0;
                    u.ready = true;
                    complete(client, 0, 0);
                    return TRUE;
                }
            }
            complete(client, -1, EINVAL);
            return TRUE;
        }
        case USBDEVFS_GETDRIVER:
        case USBDEVFS_IOCTL: complete(client, -1, ENODATA); return TRUE;  // no kernel driver bound
        case USBDEVFS_SETINTERFACE:
        case USBDEVFS_SETCONFIGURATION:
        case USBDEVFS_CLEAR_HALT:
        case USBDEVFS_RESETEP: complete(client, 0, 0); return TRUE;
        default:
            ++s.unknown_ioctls;
            complete(client, -1, ENOTTY);
            return TRUE;
    }
}

// A new connection (an open() of the node). Client objects are reused at the same address after
// a close, so the state starts over here rather than relying on client-vanished alone.
void client_connected(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer user) {
    State& s = *static_cast<State*>(user);
    std::lock_guard lock(s.mutex);
    ClientState& c = s.clients[client];
    for (Urb& u : c.urbs) g_object_unref(u.data);
    c = ClientState{};
    c.plug = s.plug;
    for (auto& claimed : s.claimed) {
        if (claimed == client) claimed = nullptr;
    }
}

void client_vanished(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer user) {
    State& s = *static_cast<State*>(user);
    std::lock_guard lock(s.mutex);
    auto it = s.clients.find(client);
    if (it != s.clients.end()) {
        for (Urb& u : it->second.urbs) g_object_unref(u.data);
        s.clients.erase(it);
    }
    for (auto& claimed : s.claimed) {
        if (claimed == client) claimed = nullptr;
    }
}

std::string hex(std::span<const std::uint8_t> bytes) {
    std::string out;
    char b[3];
    for (const std::uint8_t v : bytes) {
        std::snprintf(b, sizeof b, "%02x", v);
        out += b;
    }
    return out;
}

}  // namespace

UsbSensorEmulator::UsbSensorEmulator(UMockdevTestbed* testbed, EmulatorConfig config) : state_(std::make_unique<State>()) {
    state_->testbed = testbed;
    state_->config = std::move(config);
    state_->handler = umockdev_ioctl_base_new();
    g_signal_connect_after(state_->handler, "handle-ioctl", G_CALLBACK(handle_ioctl), state_.get());
    g_signal_connect(state_->handler, "client-connected", G_CALLBACK(client_connected), state_.get());
    g_signal_connect(state_->handler, "client-vanished", G_CALLBACK(client_vanished), state_.get());
}

UsbSensorEmulator::~UsbSensorEmulator() {
    {
        std::lock_guard lock(state_->mutex);
        for (auto& [client, c] : state_->clients) {
            for (Urb& u : c.urbs) g_object_unref(u.data);
        }
        state_->clients.clear();
    }
    g_object_unref(state_->handler);
}

void UsbSensorEmulator::plug(bool device_reset) {
    State& s = *state_;
    std::string node;
    {
        std::lock_guard lock(s.mutex);
        ++s.devnum;
        ++s.plug;
        s.present = true;
        s.claimed[0] = s.claimed[1] = nullptr;
        if (device_reset || s.plug == 1) {
            s.reset_device();
        } else if (!s.stream.empty() && s.stream.front().taken > 0) {
            // The endpoint starts afresh on the new connection: the rest of a packet cut by the unplug is lost.
            s.stream.pop_front();
        }
        node = s.dev_node();
    }
    GError* error = nullptr;
    // Attach before the device appears (usb-testing.md): an open right after the add finds the handler.
    if (!umockdev_testbed_attach_ioctl(s.testbed, node.c_str(), s.handler, &error)) {
        const std::string what = error ? error->message : "?";
        if (error) g_error_free(error);
        throw std::runtime_error("umockdev: cannot attach the ioctl handler to " + node + ": " + what);
    }
    char devnum[8];
    std::snprintf(devnum, sizeof devnum, "%03d", s.devnum);
    const std::string description = std::string("P: /devices/usb1/1-1\n") + "N: bus/usb/001/" + devnum + "\n" +
                                    "E: SUBSYSTEM=usb\nE: DEVTYPE=usb_device\nE: DRIVER=usb\nE: BUSNUM=001\nE: DEVNUM=" + devnum + "\n" +
                                    "E: DEVNAME=" + node + "\n" + "A: busnum=1\\n\nA: devnum=" + std::to_string(s.devnum) +
                                    "\\n\nA: bConfigurationValue=1\\n\nA: speed=12\\n\n" + "A: serial=" + s.config.serial +
                                    "\\n\nH: descriptors=" + hex(kDeviceDescriptor) + hex(kConfigurationDescriptor) + "\n";
    if (!umockdev_testbed_add_from_string(s.testbed, description.c_str(), &error)) {
        const std::string what = error ? error->message : "?";
        if (error) g_error_free(error);
        throw std::runtime_error("umockdev: cannot add the device: " + what);
    }
}

void UsbSensorEmulator::unplug() {
    State& s = *state_;
    std::string node;
    {
        std::lock_guard lock(s.mutex);
        s.present = false;
        node = s.dev_node();
    }
    umockdev_testbed_remove_device(s.testbed, "/sys/devices/usb1/1-1");
}

void UsbSensorEmulator::set_stalled(bool stalled) {
    std::lock_guard lock(state_->mutex);
    state_->stalled = stalled;
}

void UsbSensorEmulator::inject_garbage(std::vector<std::uint8_t> bytes) {
    std::lock_guard lock(state_->mutex);
    state_->produce();  // behind the frames due so far
    QueuedPacket q;
    q.frame = std::move(bytes);
    q.logged = false;
    state_->stream.push_back(std::move(q));
}

void UsbSensorEmulator::set_commands_ignored(bool ignored) {
    std::lock_guard lock(state_->mutex);
    state_->commands_ignored = ignored;
}

std::string UsbSensorEmulator::dev_node() const {
    std::lock_guard lock(state_->mutex);
    return state_->dev_node();
}
std::vector<SentPacket> UsbSensorEmulator::sent() const {
    std::lock_guard lock(state_->mutex);
    return state_->sent;
}
std::uint32_t UsbSensorEmulator::frames_produced() const {
    std::lock_guard lock(state_->mutex);
    return state_->frames_produced;
}
bool UsbSensorEmulator::streaming() const {
    std::lock_guard lock(state_->mutex);
    return state_->device.streams != 0;
}
std::size_t UsbSensorEmulator::commands_handled() const {
    std::lock_guard lock(state_->mutex);
    return state_->commands;
}
std::size_t UsbSensorEmulator::reap_ioctls() const {
    std::lock_guard lock(state_->mutex);
    return state_->reaps;
}
std::size_t UsbSensorEmulator::unknown_ioctls() const {
    std::lock_guard lock(state_->mutex);
    return state_->unknown_ioctls;
}

}  // namespace slv::test
