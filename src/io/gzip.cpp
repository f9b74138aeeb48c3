// zlib/gzip stream decompression for the NRRD, MetaImage and NIfTI readers (see gzip.hpp).
#include "io/gzip.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace vh {

namespace {
constexpr std::size_t kMaxChunk = std::size_t{1} << 30;  // zlib counts in uInt
constexpr std::size_t kStreamChunk = std::size_t{1} << 20;  // input buffer when streaming from a file
}

struct Inflater::State {
    z_stream zs{};
};

Inflater::Inflater(const std::byte* data, std::size_t size, Format format, FailFn fail)
    : state_(new State), data_(data), size_(size), format_(format), fail_fn_(std::move(fail)) {
    const int window = format == Format::Gzip ? 16 + MAX_WBITS : format == Format::Auto ? 32 + MAX_WBITS : MAX_WBITS;
    if (inflateInit2(&state_->zs, window) != Z_OK) {
        delete state_;
        state_ = nullptr;
        fail_fn_("cannot initialise zlib");
        throw std::logic_error("Inflater fail function returned");
    }
}

Inflater::Inflater(ReadFn read, std::uint64_t size, Format format, FailFn fail)
    : Inflater(nullptr, 0, format, std::move(fail)) {
    size_ = size;
    read_ = std::move(read);
    buffer_.resize(static_cast<std::size_t>(std::clamp<std::uint64_t>(size, 2, kStreamChunk)));  // small files: small buffer
}

Inflater::~Inflater() {
    if (state_) {
        inflateEnd(&state_->zs);
        delete state_;
    }
}

void Inflater::fail(const std::string& problem) const {
    fail_fn_(problem);
    throw std::logic_error("Inflater fail function returned");  // fail_fn_ must throw
}

void Inflater::ensure_input(std::size_t n) {
    z_stream& zs = state_->zs;
    if (!read_ || zs.avail_in >= n || consumed_ >= size_) return;
    // Move what is left to the front of the buffer and read more after it.
    std::size_t kept = zs.avail_in;
    if (kept > 0) std::memmove(buffer_.data(), zs.next_in, kept);
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buffer_.size() - kept, size_ - consumed_));
    const std::size_t got = read_(buffer_.data() + kept, want);
    if (got == 0) fail("read error in compressed data after " + std::to_string(consumed_) + " bytes");
    consumed_ += got;
    zs.next_in = reinterpret_cast<Bytef*>(buffer_.data());
    zs.avail_in = static_cast<uInt>(kept + got);
}

void Inflater::refill_input() {
    z_stream& zs = state_->zs;
    if (read_) {
        if (zs.avail_in == 0) ensure_input(1);
        return;
    }
    if (zs.avail_in == 0 && consumed_ < size_) {
        const std::size_t chunk = static_cast<std::size_t>(std::min<std::uint64_t>(kMaxChunk, size_ - consumed_));
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(data_ + consumed_));
        zs.avail_in = static_cast<uInt>(chunk);
        consumed_ += chunk;
    }
}

// Input bytes not yet consumed by zlib.
static std::uint64_t remaining_input(const z_stream& zs, std::uint64_t size, std::uint64_t consumed) {
    return zs.avail_in + (size - consumed);
}

bool Inflater::start_next_member() {
    z_stream& zs = state_->zs;
    const std::uint64_t left = remaining_input(zs, size_, consumed_);
    if (left == 0 || format_ == Format::Zlib) return false;
    ensure_input(2);
    if (read_) {
        if (!has_gzip_magic(reinterpret_cast<const std::byte*>(zs.next_in), zs.avail_in)) return false;
        if (inflateReset(&zs) != Z_OK) fail("cannot reset zlib");
        ended_ = false;
        return true;
    }
    // Peek at the next two input bytes (they may straddle a chunk boundary only in >1 GiB inputs).
    const std::byte* next = zs.avail_in > 0 ? reinterpret_cast<const std::byte*>(zs.next_in) : data_ + consumed_;
    const std::size_t contiguous = zs.avail_in > 0 ? zs.avail_in : static_cast<std::size_t>(size_ - consumed_);
    if (!has_gzip_magic(next, contiguous)) return false;
    if (inflateReset(&zs) != Z_OK) fail("cannot reset zlib");
    ended_ = false;
    return true;
}

void Inflater::inflate_some(std::byte* out, std::size_t n, std::size_t& got, bool& ended) {
    z_stream& zs = state_->zs;
    refill_input();
    zs.next_out = reinterpret_cast<Bytef*>(out);
    zs.avail_out = static_cast<uInt>(std::min(n, kMaxChunk));
    const uInt before = zs.avail_out;
    const bool had_input = zs.avail_in > 0;
    const int ret = inflate(&zs, Z_NO_FLUSH);
    got = before - zs.avail_out;
    produced_ += got;
    ended = false;
    switch (ret) {
        case Z_STREAM_END: ended = true; return;
        case Z_OK: return;
        case Z_BUF_ERROR:  // no progress possible: input exhausted (refill_input ran first)
            if (!had_input && consumed_ >= size_)
                fail("truncated compressed data: the stream ends after " + std::to_string(produced_) +
                     " decompressed bytes, before its end marker");
            fail("corrupt compressed data (zlib made no progress)");
        case Z_NEED_DICT: fail("corrupt compressed data (stream needs a preset dictionary)");
        case Z_MEM_ERROR: fail("out of memory while decompressing");
        default:
            fail(std::string("corrupt compressed data (zlib: ") + (zs.msg ? zs.msg : "invalid stream") + ")");
    }
}

void Inflater::read(std::byte* out, std::size_t n) {
    const std::uint64_t target = produced_ + n;
    while (n > 0) {
        if (ended_ && !start_next_member())
            fail("truncated compressed data: decompresses to " + std::to_string(produced_) + " bytes, expected " +
                 std::to_string(target));
        std::size_t got = 0;
        bool ended = false;
        inflate_some(out, n, got, ended);
        out += got;
        n -= got;
        if (ended) ended_ = true;
    }
}

void Inflater::skip(std::uint64_t n) {
    VoxelBytes scratch(static_cast<std::size_t>(std::min<std::uint64_t>(n, 1 << 16)));
    while (n > 0) {
        const std::size_t chunk = static_cast<std::size_t>(std::min<std::uint64_t>(n, scratch.size()));
        read(scratch.data(), chunk);
        n -= chunk;
    }
}

void Inflater::expect_end() {
    const std::uint64_t expected = produced_;
    std::byte scratch[4096];
    for (;;) {
        while (!ended_) {
            std::size_t got = 0;
            bool ended = false;
            inflate_some(scratch, sizeof scratch, got, ended);
            if (got > 0)
                fail("decompressed data is longer than expected: more than " + std::to_string(expected) +
                     " bytes (size mismatch with the header)");
            if (ended) ended_ = true;
        }
        if (!start_next_member()) break;
    }
    // Anything left must be zero padding.
    z_stream& zs = state_->zs;
    std::uint64_t trailing = 0;
    auto is_zero = [](std::byte b) { return b == std::byte{0}; };
    const std::byte* tail = reinterpret_cast<const std::byte*>(zs.next_in);
    bool zeros = std::all_of(tail, tail + zs.avail_in, is_zero);
    trailing = remaining_input(zs, size_, consumed_);
    if (read_) {
        zs.avail_in = 0;
        while (zeros && consumed_ < size_) {
            ensure_input(1);
            const std::byte* p = reinterpret_cast<const std::byte*>(zs.next_in);
            zeros = std::all_of(p, p + zs.avail_in, is_zero);
            zs.avail_in = 0;
        }
    } else {
        zeros = zeros && std::all_of(data_ + consumed_, data_ + size_, is_zero);
    }
    if (trailing > 0 && !zeros)
        fail(std::to_string(trailing) + " bytes of trailing garbage after the compressed stream");
}

bool has_gzip_magic(const std::byte* data, std::size_t size) {
    return size >= 2 && data[0] == std::byte{0x1f} && data[1] == std::byte{0x8b};
}

std::uint64_t max_inflated_size(std::uint64_t compressed_size) {
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() / 1100;
    if (compressed_size >= limit) return std::numeric_limits<std::uint64_t>::max();
    return compressed_size * 1100 + 65536;
}

}  // namespace vh
