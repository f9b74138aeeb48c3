// zlib/gzip decompression of an in-memory stream, bounded and strict: truncation, corruption and extra data are errors.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>
#include "core/voxel_buffer.hpp"

namespace vh {

// Decompresses a gzip (RFC 1952, concatenated members allowed) or zlib (RFC 1950) stream held in memory or read
// in chunks from a file.
// Gzip uses inflateInit2 with 16+MAX_WBITS, Zlib plain MAX_WBITS, Auto 32+MAX_WBITS.
// Every error is reported through `fail(problem)`, which must throw (readers pass one that throws InputError
// naming the file); the Inflater never produces more bytes than asked for, so a hostile stream cannot
// make it allocate. `data` must outlive the Inflater.
class Inflater {
public:
    enum class Format { Gzip, Zlib, Auto };  // Auto: gzip or zlib, told by the stream's header
    using FailFn = std::function<void(const std::string& problem)>;

    // Reads up to `max` input bytes into `out` and returns how many (0 only at a read error).
    using ReadFn = std::function<std::size_t(std::byte* out, std::size_t max)>;

    Inflater(const std::byte* data, std::size_t size, Format format, FailFn fail);
    // Streams `size` input bytes from `read` through a 1 MiB buffer, so a file is never held in memory compressed
    // beside its decompressed volume (peak memory: the output plus about 1 MiB).
    Inflater(ReadFn read, std::uint64_t size, Format format, FailFn fail);
    ~Inflater();
    Inflater(const Inflater&) = delete;
    Inflater& operator=(const Inflater&) = delete;

    // Produces exactly `n` decompressed bytes into `out`; fails if the stream ends first or is corrupt.
    void read(std::byte* out, std::size_t n);
    // Discards `n` decompressed bytes.
    void skip(std::uint64_t n);
    // Fails if the stream holds decompressed data beyond what was read, is missing its end, or is
    // followed by anything but further gzip members (that decompress to nothing) or zero padding.
    void expect_end();
    // Decompressed bytes produced so far.
    std::uint64_t produced() const { return produced_; }

private:
    [[noreturn]] void fail(const std::string& problem) const;
    void refill_input();
    // Streaming: makes at least `n` input bytes available in zlib's window when the input holds that many.
    void ensure_input(std::size_t n);
    bool start_next_member();  // after a member ended: true if another gzip member follows
    void inflate_some(std::byte* out, std::size_t n, std::size_t& got, bool& ended);

    struct State;
    State* state_;
    const std::byte* data_;
    std::uint64_t size_;
    std::uint64_t consumed_ = 0;  // input bytes handed to zlib so far (streaming: read from the source)
    ReadFn read_;                 // set when streaming
    VoxelBytes buffer_;
    Format format_;
    FailFn fail_fn_;
    std::uint64_t produced_ = 0;
    bool ended_ = false;
};

// True when the bytes start with the gzip magic number 1f 8b.
bool has_gzip_magic(const std::byte* data, std::size_t size);

// An upper bound on what `compressed_size` bytes of deflate data can decompress to (deflate's
// limit is about 1032:1); used to reject a header that claims far more data than a file can hold.
std::uint64_t max_inflated_size(std::uint64_t compressed_size);

}  // namespace vh
