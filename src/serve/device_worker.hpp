// The studio's device work, one job at a time (the Session is one call at a time): jobs in arrival order, and "latest
// wins" slots where a newer job replaces the one still waiting (an edit supersedes the edit before it). A run()
// job runs on its caller's thread once the device is free and it is the oldest waiting (no hand-over to another
// thread: each wake-up costs a scheduler slice on a loaded machine); post()ed jobs (searches) on the worker's own.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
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
    // Waits for the running job to finish, drops the waiting ones (run() returns false, post()'s `dropped` is called) and
    // joins the thread. Later calls do nothing; run() after it returns false.
    void stop();

private:
    struct Job {
        std::uint64_t order = 0;
        std::function<void()> work, dropped;
        bool superseded = false;  // a run() job replaced in its slot, or dropped by stop()
    };
    // Waits until `job` is the oldest waiting job and the device is free (true), or until it is superseded or
    // dropped (false); on true the device is this caller's until release().
    bool acquire(std::unique_lock<std::mutex>& lock, const std::shared_ptr<Job>& job);
    void release();
    void remove(const std::shared_ptr<Job>& job);
    void loop();

    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::map<std::string, std::shared_ptr<Job>> slots_;  // run() jobs waiting, by slot ("" never used)
    std::deque<std::shared_ptr<Job>> queue_;              // run() jobs without a slot and post()ed jobs, in order
    std::deque<std::shared_ptr<Job>> posted_;             // post()ed jobs the worker thread has yet to take
    std::uint64_t next_order_ = 0;
    bool busy_ = false, stopping_ = false;
    std::thread thread_;
};

}  // namespace vh::serve
