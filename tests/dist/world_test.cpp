// Tests of dist/world outside mpirun: a world of one process, whose collectives are the identities they reduce to,
// and whose failure report is one line. (The several-rank runs are the mpirun runs of mpi_cli_test.cpp.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "dist/world.hpp"

namespace vh {
namespace {

struct OneProcess {
    int argc = 1;
    char name[16] = "world_test";
    char* args[2] = {name, nullptr};
    char** argv = args;
};

TEST(World, OutsideMpirunIsOneProcessWithoutMpi) {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) ASSERT_EQ(std::getenv(v), nullptr) << v;
    OneProcess p;
    const dist::World world(p.argc, p.argv);
    EXPECT_FALSE(world.uses_mpi());
    EXPECT_EQ(world.rank(), 0);
    EXPECT_EQ(world.size(), 1);
    EXPECT_EQ(world.local_rank(), 0);
    EXPECT_TRUE(world.is_root());
    EXPECT_EQ(p.argc, 1);  // argv untouched
}

TEST(World, CollectivesOfOneProcessAreTheirIdentities) {
    OneProcess p;
    const dist::World world(p.argc, p.argv);
    const std::vector<std::byte> mine{std::byte{1}, std::byte{2}, std::byte{250}};
    const auto gathered = world.all_gather(mine);
    ASSERT_EQ(gathered.size(), 1u);
    EXPECT_EQ(gathered[0], mine);
    EXPECT_EQ(world.sum(0xFFFF'FFFF'FFFFull), 0xFFFF'FFFF'FFFFull);
    std::vector<std::uint64_t> values{3, 1, 4, 1, 5};
    world.sum_to_root(values);
    EXPECT_EQ(values, (std::vector<std::uint64_t>{3, 1, 4, 1, 5}));
    // The exclusive scan: no rank comes before the only one, so its incoming depth images are zero in both orders.
    for (bool reverse : {false, true}) {
        std::vector<std::uint64_t> image{7, 0, 123456789};
        world.exscan_depths(image, reverse);
        EXPECT_EQ(image, (std::vector<std::uint64_t>(3, 0)));
    }
    EXPECT_EQ(world.finish(), 0);
}

TEST(World, AFailurePrintsOneLineWithoutARankAndExitsOne) {
    OneProcess p;
    const dist::World world(p.argc, p.argv);
    testing::internal::CaptureStderr();
    const int status = world.fail("volume.nhdr: truncated");
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(status, 1);
    EXPECT_EQ(err, "vishist: error: volume.nhdr: truncated\n");
}

}  // namespace
}  // namespace vh
