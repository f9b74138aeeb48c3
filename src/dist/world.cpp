// The processes of one run over MPI (Open MPI), or one process when not launched by mpirun or built without MPI.
#include "dist/world.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#ifdef VISHIST_HAVE_MPI
#include <mpi.h>
#endif

#include "render/slab_visibility.hpp"

namespace vh::dist {

#ifdef VISHIST_HAVE_MPI
struct World::Handles {
    MPI_Comm reversed = MPI_COMM_NULL;  // the ranks of MPI_COMM_WORLD in reverse order
    MPI_Op depth_sum = MPI_OP_NULL;     // depth_sum of MPI_UINT64_T images, element by element
};
#else
struct World::Handles {};
#endif

namespace {

#ifdef VISHIST_HAVE_MPI
// The user-defined MPI_Op of exscan_depths: inout[i] = depth_sum(in[i], inout[i]) (associative and commutative).
void depth_sum_op(void* in, void* inout, int* length, MPI_Datatype*) {
    const auto* a = static_cast<const std::uint64_t*>(in);
    auto* b = static_cast<std::uint64_t*>(inout);
    for (int i = 0; i < *length; ++i) b[i] = depth_sum(a[i], b[i]);
}
#endif

bool launched_by_mpi() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
        if (const char* v = std::getenv(name); v && *v) return true;
    return false;
}

}  // namespace

World::World(int& argc, char**& argv) {
#ifdef VISHIST_HAVE_MPI
    if (!launched_by_mpi()) return;
    MPI_Init(&argc, &argv);
    mpi_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
    MPI_Comm_rank(local, &local_rank_);
    MPI_Comm_free(&local);
    handles_ = std::make_unique<Handles>();
    MPI_Comm_split(MPI_COMM_WORLD, 0, size_ - 1 - rank_, &handles_->reversed);
    MPI_Op_create(&depth_sum_op, 1, &handles_->depth_sum);
#else
    (void)argc;
    (void)argv;
    (void)launched_by_mpi;
#endif
}

World::~World() {
#ifdef VISHIST_HAVE_MPI
    if (mpi_) {
        MPI_Op_free(&handles_->depth_sum);
        MPI_Comm_free(&handles_->reversed);
        MPI_Finalize();
    }
#endif
}

int World::agree(bool failing) const {
#ifdef VISHIST_HAVE_MPI
    if (!mpi_) return failing ? 0 : -1;
    int flag = failing ? 1 : 0, any = 0;
    MPI_Allreduce(&flag, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (!any) return -1;
    int mine = failing ? rank_ : size_, lowest = 0;
    MPI_Allreduce(&mine, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return lowest;
#else
    return failing ? 0 : -1;
#endif
}

void World::check_peers() const {
    if (const int failed = agree(false); failed >= 0) throw PeerFailed(failed);
}

std::vector<std::vector<std::byte>> World::all_gather(std::span<const std::byte> mine) const {
    std::vector<std::vector<std::byte>> out;
    if (!mpi_) {
        out.emplace_back(mine.begin(), mine.end());
        return out;
    }
#ifdef VISHIST_HAVE_MPI
    check_peers();
    // Sizes first (64-bit), then the bytes in chunks of at most 1 GiB per rank (MPI counts are int).
    std::uint64_t my_size = mine.size();
    std::vector<std::uint64_t> sizes(static_cast<std::size_t>(size_));
    MPI_Allgather(&my_size, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
    out.resize(sizes.size());
    for (std::size_t r = 0; r < sizes.size(); ++r) out[r].resize(sizes[r]);
    constexpr std::uint64_t kChunk = std::uint64_t{1} << 30;
    std::uint64_t largest = 0;
    for (std::uint64_t s : sizes) largest = std::max(largest, s);
    for (std::uint64_t offset = 0; offset < largest; offset += kChunk) {
        std::vector<int> counts(sizes.size()), displs(sizes.size());
        std::uint64_t total = 0;
        for (std::size_t r = 0; r < sizes.size(); ++r) {
            const std::uint64_t left = sizes[r] > offset ? sizes[r] - offset : 0;
            counts[r] = static_cast<int>(std::min(left, kChunk));
            displs[r] = static_cast<int>(total);
            total += static_cast<std::uint64_t>(counts[r]);
        }
        std::vector<std::byte> gathered(total);
        const int my_count = counts[static_cast<std::size_t>(rank_)];
        MPI_Allgatherv(mine.data() + offset, my_count, MPI_BYTE, gathered.data(), counts.data(), displs.data(),
                       MPI_BYTE, MPI_COMM_WORLD);
        for (std::size_t r = 0; r < sizes.size(); ++r)
            std::memcpy(out[r].data() + offset, gathered.data() + displs[r], static_cast<std::size_t>(counts[r]));
    }
#endif
    return out;
}

std::uint64_t World::sum(std::uint64_t mine) const {
    if (!mpi_) return mine;
    std::uint64_t total = mine;
#ifdef VISHIST_HAVE_MPI
    check_peers();
    MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
#endif
    return total;
}

void World::sum_to_root([[maybe_unused]] std::vector<std::uint64_t>& values) const {
    if (!mpi_) return;
#ifdef VISHIST_HAVE_MPI
    check_peers();
    constexpr std::size_t kChunk = std::size_t{1} << 27;  // MPI counts are int
    for (std::size_t at = 0; at < values.size(); at += kChunk) {
        const int n = static_cast<int>(std::min(kChunk, values.size() - at));
        if (rank_ == 0) MPI_Reduce(MPI_IN_PLACE, values.data() + at, n, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
        else MPI_Reduce(values.data() + at, nullptr, n, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    }
#endif
}

void World::exscan_depths(std::vector<std::uint64_t>& image, [[maybe_unused]] bool reverse) const {
    if (!mpi_) {
        std::fill(image.begin(), image.end(), 0);  // no rank before the only one
        return;
    }
#ifdef VISHIST_HAVE_MPI
    check_peers();
    const MPI_Comm comm = reverse ? handles_->reversed : MPI_COMM_WORLD;
    const bool first = (reverse ? size_ - 1 - rank_ : rank_) == 0;
    constexpr std::size_t kChunk = std::size_t{1} << 27;
    std::vector<std::uint64_t> before(std::min(kChunk, image.size()));
    for (std::size_t at = 0; at < image.size(); at += kChunk) {
        const int n = static_cast<int>(std::min(kChunk, image.size() - at));
        MPI_Exscan(image.data() + at, before.data(), n, MPI_UINT64_T, handles_->depth_sum, comm);
        // MPI_Exscan leaves the first rank's result undefined: its incoming image is no depth at all.
        if (first) std::fill(image.begin() + static_cast<std::ptrdiff_t>(at), image.begin() + static_cast<std::ptrdiff_t>(at) + n, 0);
        else std::copy(before.begin(), before.begin() + n, image.begin() + static_cast<std::ptrdiff_t>(at));
    }
#endif
}

int World::fail(const std::string& message) const {
    const int reporter = agree(true);
    if (reporter == rank_) {
        if (size_ > 1) std::fprintf(stderr, "vishist: error: rank %d: %s\n", rank_, message.c_str());
        else std::fprintf(stderr, "vishist: error: %s\n", message.c_str());
    }
    return 1;
}

int World::finish() const { return agree(false) >= 0 ? 1 : 0; }

}  // namespace vh::dist
