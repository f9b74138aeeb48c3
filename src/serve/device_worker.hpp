// The one thread that runs the studio's device work (the Session is one call at a time): jobs in arrival order, and
// "latest wins" slots where a newer job replaces the one still waiting (an edit supersedes the edit before it).
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace vh::serve {

class DeviceWorker {
public:
    DeviceWorker();
    ~DeviceWorker();  // stop()
    DeviceWorker(const DeviceWorker&) = delete;
    DeviceWorker& operator=(const DeviceWorker&) = delete;

    // Runs `work` on the worker thread and waits for it; its exception is rethrown here. A later run() in the same
    // `slot` that arrives while this one still waits supersedes it: this one then returns false without running.
    bool run(const std::string& slot, std::function<void()> work);
    // Queues `work` (a search) without waiting; `dropped` is called instead when the worker stops before it ran.
    void post(std::function<void()> work, std::function<void()> dropped);
    // Jobs waiting now (tests and the status line).
    std::size_t waiting() const;
    // Lets the running job finish, drops the waiting ones (run() returns false, post()'s `dropped` is called) and
    // joins the thread. Later calls do nothing; run() after it returns false.
    void stop();

private:
    struct Job {
        std::uint64_t order = 0;
        std::function<void()> work, dropped;
        std::shared_ptr<std::promise<bool>> done;  // run()'s: true when it ran, false when superseded or dropped
    };
    void loop();
    static void drop(Job& job);

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::map<std::string, Job> slots_;
    std::deque<Job> queue_;
    std::uint64_t next_order_ = 0;
    bool stopping_ = false;
    std::thread thread_;
};

}  // namespace vh::serve
