#include "board.hpp"

namespace slv::board {

const char* describe(CameraStatus status) {
    switch (status) {
        case CameraStatus::Ready: return "frame ready";
        case CameraStatus::NotReady: return "no frame yet";
        case CameraStatus::EndOfStream: return "no more frames";
        case CameraStatus::Error: return "camera error: frame lost";
    }
    return "unknown camera status";
}

const char* describe(StorageStatus status) {
    switch (status) {
        case StorageStatus::Ok: return "ok";
        case StorageStatus::Empty: return "no table stored";
        case StorageStatus::TooLarge: return "stored table larger than the buffer";
        case StorageStatus::Error: return "table storage failed";
    }
    return "unknown storage status";
}

}  // namespace slv::board
