// The studio's device worker: arrival order, latest-wins slots, errors carried back, stop dropping what waits.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <stdexcept>
#include <thread>
#include <vector>

#include "serve/device_worker.hpp"

namespace vh::serve {
namespace {

// Holds the worker inside a job until released, so that the next jobs are known to wait.
struct Gate {
    std::promise<void> entered, release;
    std::shared_future<void> released = release.get_future().share();
};

TEST(DeviceWorker, ALaterJobInTheSameSlotSupersedesTheWaitingOne) {
    DeviceWorker worker;
    Gate gate;
    std::thread holder([&] {
        worker.run("hold", [&] {
            gate.entered.set_value();
            gate.released.wait();
        });
    });
    gate.entered.get_future().wait();
    std::vector<int> ran;
    std::future<bool> first = std::async(std::launch::async, [&] { return worker.run("edit", [&] { ran.push_back(1); }); });
    while (worker.waiting() < 1) std::this_thread::yield();
    std::future<bool> other = std::async(std::launch::async, [&] { return worker.run("other", [&] { ran.push_back(3); }); });
    while (worker.waiting() < 2) std::this_thread::yield();
    std::future<bool> second = std::async(std::launch::async, [&] { return worker.run("edit", [&] { ran.push_back(2); }); });
    EXPECT_FALSE(first.get());  // answered at once, never run
    gate.release.set_value();
    EXPECT_TRUE(second.get());
    EXPECT_TRUE(other.get());
    holder.join();
    // The oldest waiting job first: "other" arrived before the edit that replaced the first.
    EXPECT_EQ(ran, (std::vector<int>{3, 2}));
}

TEST(DeviceWorker, ErrorsComeBackToTheCallerAndTheWorkerGoesOn) {
    DeviceWorker worker;
    EXPECT_THROW(worker.run("a", [] { throw std::runtime_error("device lost"); }), std::runtime_error);
    int value = 0;
    EXPECT_TRUE(worker.run("a", [&] { value = 7; }));
    EXPECT_EQ(value, 7);
}

TEST(DeviceWorker, StopLetsTheRunningJobFinishAndDropsTheWaitingOnes) {
    DeviceWorker worker;
    Gate gate;
    std::atomic<bool> finished{false}, dropped{false}, posted_ran{false};
    std::thread holder([&] {
        EXPECT_TRUE(worker.run("hold", [&] {
            gate.entered.set_value();
            gate.released.wait();
            finished = true;
        }));
    });
    gate.entered.get_future().wait();
    worker.post([&] { posted_ran = true; }, [&] { dropped = true; });
    std::future<bool> waiting = std::async(std::launch::async, [&] { return worker.run("edit", [] {}); });
    while (worker.waiting() < 2) std::this_thread::yield();
    std::thread stopper([&] { worker.stop(); });
    EXPECT_FALSE(waiting.get());
    gate.release.set_value();
    stopper.join();
    holder.join();
    EXPECT_TRUE(finished);
    EXPECT_TRUE(dropped);
    EXPECT_FALSE(posted_ran);
    EXPECT_FALSE(worker.run("late", [] {}));
}

}  // namespace
}  // namespace vh::serve
