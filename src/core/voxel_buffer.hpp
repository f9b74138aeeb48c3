// The bytes of a volume: owned (a vector, what readers fill) or borrowed from caller memory that a shared owner
// handle keeps alive (a numpy array, zero-copy); vector-like either way.
#pragma once
#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace vh {

// Voxel bytes are allocated page-aligned, so that an OpenCL CPU device (PoCL wants 128 bytes) can read them in place
// with CL_MEM_USE_HOST_PTR instead of copying them (render/device_volume.cpp); malloc's large blocks are not.
template <class T>
struct VoxelAllocator {
    using value_type = T;
    static constexpr std::size_t kAlignment = 4096;
    VoxelAllocator() = default;
    template <class U>
    VoxelAllocator(const VoxelAllocator<U>&) {}  // NOLINT: rebinding
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{kAlignment})); }
    void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{kAlignment}); }
    template <class U>
    bool operator==(const VoxelAllocator<U>&) const { return true; }
};
// What readers fill (src/io) and a Volume owns.
using VoxelBytes = std::vector<std::byte, VoxelAllocator<std::byte>>;

class VoxelBuffer {
public:
    VoxelBuffer() = default;
    VoxelBuffer(VoxelBytes owned) : owned_(std::move(owned)) {}  // NOLINT: a vector is a buffer
    VoxelBuffer& operator=(VoxelBytes owned) {
        owned_ = std::move(owned);
        owner_.reset();
        borrowed_ = nullptr;
        borrowed_size_ = 0;
        return *this;
    }
    // `size` bytes at `bytes`, not copied: `owner` keeps them alive and unchanged while any copy of the buffer lives
    // (copies share the view). Writing through a non-const accessor copies them into an owned vector first.
    static VoxelBuffer borrow(std::shared_ptr<const void> owner, const std::byte* bytes, std::size_t size);

    bool borrowed() const { return owner_ != nullptr; }
    std::size_t size() const { return owner_ ? borrowed_size_ : owned_.size(); }
    bool empty() const { return size() == 0; }
    const std::byte* data() const { return owner_ ? borrowed_ : owned_.data(); }
    const std::byte* begin() const { return data(); }
    const std::byte* end() const { return data() + size(); }
    const std::byte& operator[](std::size_t i) const { return data()[i]; }

    // Mutable access (readers, tests): owned bytes only, so a borrowed buffer is copied first.
    std::byte* data() { return own().data(); }
    std::byte* begin() { return data(); }
    std::byte* end() { return data() + size(); }
    std::byte& operator[](std::size_t i) { return data()[i]; }
    void resize(std::size_t n) { own().resize(n); }
    void assign(std::size_t n, std::byte value) { own().assign(n, value); }

    friend bool operator==(const VoxelBuffer& a, const VoxelBuffer& b);

private:
    VoxelBytes& own();

    VoxelBytes owned_;
    std::shared_ptr<const void> owner_;  // set when borrowed
    const std::byte* borrowed_ = nullptr;
    std::size_t borrowed_size_ = 0;
};

}  // namespace vh
