#pragma once
// The board interface the portable firmware core (firmware/core/) runs on: camera, link, time
// base, table storage and watchdog. One implementation per board (board/mps2_an500/ for QEMU);
// nothing here names a peripheral. No heap, no exceptions: every call returns a status or a count.
//
// Virtual interfaces without virtual destructors: the core never owns or deletes a board object
// (a virtual destructor would pull operator delete into the image).
#include <cstddef>
#include <cstdint>
#include <span>

#include "slv/image/image_view.hpp"

namespace slv::board {

// What the camera says about a frame: its place in the sequence and when it was exposed.
struct FrameInfo {
    std::uint32_t sequence = 0;           // counts every frame the sensor exposed, including ones the loop missed
    std::uint64_t exposure_start_us = 0;  // device microseconds (Clock::now_us's time base)
    std::uint32_t exposure_us = 0;        // exposure duration
    std::uint16_t width = 0;
    std::uint16_t height = 0;
};

enum class CameraStatus : std::uint8_t {
    Ready,        // a frame (or row) is there
    NotReady,     // nothing yet: poll again
    EndOfStream,  // no more frames will come (a recorded source is exhausted)
    Error,        // the source failed (read error, bad frame header): the frame is lost
};
[[nodiscard]] const char* describe(CameraStatus status);

// One row of the current frame, valid until the next row_ready() or release.
struct RowView {
    const std::uint8_t* pixels = nullptr;
    std::uint16_t v = 0;  // row index in the frame
    FrameInfo frame{};    // the frame this row belongs to
};

class Camera {
public:
    // Whole-frame mode: on Ready, `info` and `view` describe a complete frame in the board's frame
    // buffer, valid until release_frame(). On Error, `info.sequence` is the lost frame's number.
    virtual CameraStatus frame_ready(FrameInfo& info, image::ImageView& view) = 0;
    virtual void release_frame() = 0;
    // Row mode (line streaming): rows of the next frame in order, top to bottom, one at a time.
    virtual CameraStatus row_ready(RowView& row) = 0;

protected:
    ~Camera() = default;
};

struct LinkCounters {
    std::uint64_t bytes_out = 0;      // bytes put on the wire
    std::uint64_t bytes_in = 0;       // bytes received
    std::uint32_t write_refused = 0;  // bytes write() could not take (buffer full): the caller's retry or loss
    std::uint32_t bytes_lost_in = 0;  // received bytes lost (receiver overrun, buffer full)
};

// A byte link to the host (packets out, commands in). Both calls never block.
class Link {
public:
    // Takes up to bytes.size() bytes for sending; returns how many it took (0 when its buffer is full).
    virtual std::size_t write(std::span<const std::uint8_t> bytes) = 0;
    // Gives up to out.size() received bytes; returns how many (0 when none are waiting).
    virtual std::size_t read(std::span<std::uint8_t> out) = 0;
    // Moves buffered bytes towards the wire; call often (polled ports send from here).
    virtual void service() = 0;
    // Bytes taken by write() and not yet on the wire.
    [[nodiscard]] virtual std::size_t pending() const = 0;
    [[nodiscard]] virtual LinkCounters counters() const = 0;

protected:
    ~Link() = default;
};

// The device's microsecond clock: 64 bits from boot, so it does not wrap in any survey.
class Clock {
public:
    [[nodiscard]] virtual std::uint64_t now_us() = 0;

protected:
    ~Clock() = default;
};

enum class StorageStatus : std::uint8_t {
    Ok,
    Empty,     // nothing stored for this table yet
    TooLarge,  // the stored table does not fit the caller's buffer (or the store's)
    Error,     // the store failed (read or write error)
};
[[nodiscard]] const char* describe(StorageStatus status);

// Non-volatile storage of the two lasers' compact sheet tables in their stored byte form
// (triangulation::store_table / load_table check them; the storage only keeps bytes).
class TableStorage {
public:
    // Reads laser `laser`'s (0, 1) stored table into `out`; `size` is its length on Ok.
    virtual StorageStatus read_table(int laser, std::span<std::uint8_t> out, std::size_t& size) = 0;
    virtual StorageStatus write_table(int laser, std::span<const std::uint8_t> bytes) = 0;

protected:
    ~TableStorage() = default;
};

class Watchdog {
public:
    // Called from the watchdog's interrupt when it expires (a stuck loop), before the board resets
    // or stops: counts the expiry in telemetry. Must be short and must not block.
    using ExpiryHook = void (*)(void* context);

    // Starts the watchdog: if it is not kicked within `timeout_us`, it expires.
    virtual void start(std::uint32_t timeout_us, ExpiryHook hook, void* context) = 0;
    virtual void kick() = 0;
    // Watchdog expiries before this boot (a stuck loop the board recovered from), for telemetry.
    [[nodiscard]] virtual std::uint32_t expiries() const = 0;

protected:
    ~Watchdog() = default;
};

struct Board {
    Camera& camera;
    Link& link;
    Clock& clock;
    TableStorage& tables;
    Watchdog& watchdog;
};

}  // namespace slv::board
