// Byte-order helpers: host endianness, in-place swapping of voxel arrays, and unaligned little/big-endian loads.
#pragma once
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

namespace vh {

inline constexpr bool kHostIsBigEndian = std::endian::native == std::endian::big;

// Reverses the bytes of each `element_size`-byte element of `data` (a no-op for element_size 1).
inline void swap_bytes_inplace(std::byte* data, std::size_t size, std::size_t element_size) {
    if (element_size <= 1) return;
    for (std::size_t i = 0; i + element_size <= size; i += element_size)
        for (std::size_t a = 0, b = element_size - 1; a < b; ++a, --b) std::swap(data[i + a], data[i + b]);
}

// Converts voxel bytes stored with the given byte order to host order.
inline void to_host_order(std::byte* data, std::size_t size, std::size_t element_size, bool stored_big_endian) {
    if (stored_big_endian != kHostIsBigEndian) swap_bytes_inplace(data, size, element_size);
}

// Loads a T from possibly unaligned bytes stored in the given byte order.
template <typename T>
T load_scalar(const std::byte* p, bool stored_big_endian) {
    std::byte tmp[sizeof(T)];
    std::memcpy(tmp, p, sizeof(T));
    to_host_order(tmp, sizeof(T), sizeof(T), stored_big_endian);
    T v;
    std::memcpy(&v, tmp, sizeof(T));
    return v;
}

}  // namespace vh
