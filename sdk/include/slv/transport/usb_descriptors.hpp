#pragma once
// The sensor's USB descriptors (docs/usb.md), byte for byte: what the device presents and what the
// host looks for. One configuration, two interfaces: 0 = HID control (interrupt IN 0x81 / OUT 0x01,
// 64-byte reports carrying command and reply frames), 1 = vendor-specific packet stream (bulk IN
// 0x82 / OUT 0x02, the protocol's byte stream with the UART's framing). The vendor and product ids
// are placeholders (pid.codes' test id) until real ones are assigned.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace slv::transport {

inline constexpr std::uint16_t kPlaceholderVendorId = 0x1209;   // pid.codes: open-source vendor id
inline constexpr std::uint16_t kPlaceholderProductId = 0x0001;  // pid.codes' test product id: never ship it
inline constexpr std::uint16_t kDeviceRelease = 0x0100;         // bcdDevice 1.00

inline constexpr int kHidInterface = 0;
inline constexpr int kStreamInterface = 1;
inline constexpr std::uint8_t kHidInEndpoint = 0x81;
inline constexpr std::uint8_t kHidOutEndpoint = 0x01;
inline constexpr std::uint8_t kStreamInEndpoint = 0x82;
inline constexpr std::uint8_t kStreamOutEndpoint = 0x02;
inline constexpr std::uint16_t kFullSpeedPacketBytes = 64;  // wMaxPacketSize of every endpoint

// String descriptor indices and the texts of the placeholder device (the serial is per device).
inline constexpr std::uint8_t kManufacturerString = 1;
inline constexpr std::uint8_t kProductString = 2;
inline constexpr std::uint8_t kSerialString = 3;
inline constexpr std::uint8_t kHidInterfaceString = 4;
inline constexpr std::uint8_t kStreamInterfaceString = 5;
inline constexpr std::string_view kManufacturerText = "SLV (placeholder vendor)";
inline constexpr std::string_view kProductText = "SLV pipeline sensor";
inline constexpr std::string_view kHidInterfaceText = "SLV control (HID)";
inline constexpr std::string_view kStreamInterfaceText = "SLV packet stream";
inline constexpr std::uint16_t kLanguageEnUs = 0x0409;

// The HID report descriptor: vendor page 0xFF00, one 64-byte input report (device -> host) and
// one 64-byte output report (host -> device), no report ids.
inline constexpr std::array<std::uint8_t, 34> kHidReportDescriptor = {
    0x06, 0x00, 0xFF,  // Usage Page (vendor 0xFF00)
    0x09, 0x01,        // Usage (1: SLV control)
    0xA1, 0x01,        // Collection (Application)
    0x09, 0x02,        //   Usage (2: reply fragments)
    0x15, 0x00,        //   Logical Minimum (0)
    0x26, 0xFF, 0x00,  //   Logical Maximum (255)
    0x75, 0x08,        //   Report Size (8 bits)
    0x95, 0x40,        //   Report Count (64)
    0x81, 0x02,        //   Input (Data, Variable, Absolute)
    0x09, 0x03,        //   Usage (3: command fragments)
    0x15, 0x00,        //   Logical Minimum (0)
    0x26, 0xFF, 0x00,  //   Logical Maximum (255)
    0x75, 0x08,        //   Report Size (8 bits)
    0x95, 0x40,        //   Report Count (64)
    0x91, 0x02,        //   Output (Data, Variable, Absolute)
    0xC0,              // End Collection
};

// One descriptor field (or one descriptor) a row, as the USB specification tables them.
// clang-format off
inline constexpr std::array<std::uint8_t, 18> kDeviceDescriptor = {
    18, 0x01,                                   // bLength, DEVICE
    0x00, 0x02,                                 // bcdUSB 2.00
    0x00, 0x00, 0x00,                           // class, subclass, protocol: per interface
    64,                                         // bMaxPacketSize0
    kPlaceholderVendorId & 0xFF, kPlaceholderVendorId >> 8,    // idVendor
    kPlaceholderProductId & 0xFF, kPlaceholderProductId >> 8,  // idProduct
    kDeviceRelease & 0xFF, kDeviceRelease >> 8,                // bcdDevice
    kManufacturerString, kProductString, kSerialString,        // iManufacturer, iProduct, iSerialNumber
    1,                                                         // bNumConfigurations
};

// Configuration 1 with both interfaces, their HID class descriptor and endpoints (64 bytes).
inline constexpr std::array<std::uint8_t, 9 + 9 + 9 + 7 + 7 + 9 + 7 + 7> kConfigurationDescriptor = {
    // configuration: wTotalLength 64, 2 interfaces, value 1, no string, bus powered, 100 mA
    9, 0x02, 64, 0, 2, 1, 0, 0x80, 50,
    // interface 0: HID, no boot protocol, 2 endpoints
    9, 0x04, kHidInterface, 0, 2, 0x03, 0x00, 0x00, kHidInterfaceString,
    // HID 1.11, no country, 1 report descriptor of kHidReportDescriptor.size() bytes
    9, 0x21, 0x11, 0x01, 0x00, 1, 0x22, static_cast<std::uint8_t>(kHidReportDescriptor.size()), 0,
    // interrupt IN 0x81 and OUT 0x01, 64 bytes, every 1 ms
    7, 0x05, kHidInEndpoint, 0x03, 64, 0, 1,
    7, 0x05, kHidOutEndpoint, 0x03, 64, 0, 1,
    // interface 1: vendor specific, 2 endpoints
    9, 0x04, kStreamInterface, 0, 2, 0xFF, 0x00, 0x00, kStreamInterfaceString,
    // bulk IN 0x82 and OUT 0x02, 64 bytes (full speed)
    7, 0x05, kStreamInEndpoint, 0x02, 64, 0, 0,
    7, 0x05, kStreamOutEndpoint, 0x02, 64, 0, 0,
};
// clang-format on
static_assert(kConfigurationDescriptor.size() == 64, "wTotalLength above");

}  // namespace slv::transport
