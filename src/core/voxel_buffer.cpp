// Owned or borrowed volume bytes (see voxel_buffer.hpp).
#include "core/voxel_buffer.hpp"

#include <algorithm>

namespace vh {

VoxelBuffer VoxelBuffer::borrow(std::shared_ptr<const void> owner, const std::byte* bytes, std::size_t size) {
    VoxelBuffer b;
    b.owner_ = owner ? std::move(owner) : std::shared_ptr<const void>(bytes, [](const void*) {});
    b.borrowed_ = bytes;
    b.borrowed_size_ = size;
    return b;
}

VoxelBytes& VoxelBuffer::own() {
    if (owner_) {
        owned_.assign(borrowed_, borrowed_ + borrowed_size_);
        owner_.reset();
        borrowed_ = nullptr;
        borrowed_size_ = 0;
    }
    return owned_;
}

bool operator==(const VoxelBuffer& a, const VoxelBuffer& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

}  // namespace vh
