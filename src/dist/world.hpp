// The processes of one run: an MPI world when launched by mpirun (MPI build), else a world of one process.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace vh::dist {

// Thrown on the healthy ranks at a collective step when another rank failed; that rank prints the message.
class PeerFailed : public Error {
public:
    explicit PeerFailed(int rank) : Error("rank " + std::to_string(rank) + " failed"), rank_(rank) {}
    int rank() const noexcept { return rank_; }

private:
    int rank_;
};

// Owns MPI_Init/MPI_Finalize. Every collective step first agrees that no rank failed (one MPI_Allreduce of a flag):
// a rank that throws calls fail(), which is that same agreement with the flag set, so the other ranks leave their
// next collective step (or finish()) with PeerFailed instead of waiting for it forever.
class World {
public:
    // Joins MPI when built with it and the environment shows an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE,
    // PMIX_RANK or PMI_RANK); otherwise a world of one process, with no MPI call at all.
    World(int& argc, char**& argv);
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    // Rank among the processes of this machine (MPI_COMM_TYPE_SHARED): which local device this rank takes.
    int local_rank() const { return local_rank_; }
    bool is_root() const { return rank_ == 0; }
    bool uses_mpi() const { return mpi_; }

    // Every rank's bytes, in rank order, on every rank. Throws PeerFailed when a rank has failed.
    std::vector<std::vector<std::byte>> all_gather(std::span<const std::byte> mine) const;
    // The sum over ranks. Throws PeerFailed when a rank has failed.
    std::uint64_t sum(std::uint64_t mine) const;
    // Element by element, the sums of every rank's `values` on rank 0 (other ranks keep theirs): integers, so the
    // same bits in any order of addition. Throws PeerFailed when a rank has failed.
    void sum_to_root(std::vector<std::uint64_t>& values) const;
    // The exclusive scan of depth images (render/slab_visibility.hpp): `image` becomes, ray by ray, the depth_sum of
    // the images of the ranks before this one, in rank order or, when `reverse`, in reverse rank order (the first
    // rank of that order gets zeros). One MPI_Exscan with a user-defined operator (depth_sum) per chunk of at most
    // 2^27 rays, over MPI_COMM_WORLD or a communicator of the ranks in reverse order. All ranks pass images of the
    // same length. Throws PeerFailed when a rank has failed.
    void exscan_depths(std::vector<std::uint64_t>& image, bool reverse) const;
    // The rank's failure, agreed with all ranks: the lowest failing rank prints "vishist: error: [rank R: ]message"
    // to stderr, every rank gets the exit status 1.
    int fail(const std::string& message) const;
    // The last agreement of a run: 0 when no rank failed, else 1 (the failing rank printed its message).
    int finish() const;

private:
    // -1 when no rank failed, else the lowest failing rank (-1 without MPI).
    int agree(bool failing) const;
    void check_peers() const;

    bool mpi_ = false;
    int rank_ = 0, size_ = 1, local_rank_ = 0;
    // MPI handles (MPI_Comm, MPI_Op) of the reversed communicator and the depth operator, created with the world.
    struct Handles;
    std::unique_ptr<Handles> handles_;
};

}  // namespace vh::dist
