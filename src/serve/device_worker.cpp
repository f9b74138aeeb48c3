// The studio's device work, one job at a time (see device_worker.hpp).
#include "serve/device_worker.hpp"

#include <algorithm>

namespace vh::serve {

DeviceWorker::DeviceWorker() : thread_([this] { loop(); }) {}

DeviceWorker::~DeviceWorker() { stop(); }

void DeviceWorker::remove(const std::shared_ptr<Job>& job) {
    for (auto it = slots_.begin(); it != slots_.end(); ++it)
        if (it->second == job) {
            slots_.erase(it);
            return;
        }
    queue_.erase(std::remove(queue_.begin(), queue_.end(), job), queue_.end());
}

bool DeviceWorker::acquire(std::unique_lock<std::mutex>& lock, const std::shared_ptr<Job>& job) {
    auto oldest = [this] {
        std::uint64_t order = UINT64_MAX;
        for (const auto& [slot, j] : slots_) order = std::min(order, j->order);
        if (!queue_.empty()) order = std::min(order, queue_.front()->order);
        return order;
    };
    changed_.wait(lock, [&] { return job->superseded || (!busy_ && oldest() == job->order); });
    if (job->superseded) return false;
    remove(job);
    busy_ = true;
    return true;
}

void DeviceWorker::release() {
    {
        std::lock_guard lock(mutex_);
        busy_ = false;
    }
    changed_.notify_all();
}

bool DeviceWorker::run(const std::string& slot, std::function<void()> work) {
    auto job = std::make_shared<Job>();
    job->work = std::move(work);
    {
        std::unique_lock lock(mutex_);
        if (stopping_) return false;
        job->order = next_order_++;
        if (slot.empty()) {
            queue_.push_back(job);
        } else {
            auto& waiting = slots_[slot];
            if (waiting) waiting->superseded = true;  // the newer edit wins
            waiting = job;
        }
        changed_.notify_all();
        if (!acquire(lock, job)) return false;
    }
    struct Release {
        DeviceWorker* worker;
        ~Release() { worker->release(); }
    } release{this};
    job->work();  // its exception reaches the caller (after the device is released)
    return true;
}

void DeviceWorker::post(std::function<void()> work, std::function<void()> dropped) {
    auto job = std::make_shared<Job>();
    job->work = std::move(work);
    job->dropped = std::move(dropped);
    {
        std::lock_guard lock(mutex_);
        if (!stopping_) {
            job->order = next_order_++;
            queue_.push_back(job);
            posted_.push_back(job);
            job = nullptr;
        }
    }
    if (job) job->dropped();
    changed_.notify_all();
}

std::size_t DeviceWorker::waiting() const {
    std::lock_guard lock(mutex_);
    return slots_.size() + queue_.size();
}

void DeviceWorker::loop() {
    for (;;) {
        std::shared_ptr<Job> job;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [this] { return stopping_ || !posted_.empty(); });
            if (stopping_) return;
            job = posted_.front();
            posted_.pop_front();
            if (!acquire(lock, job)) continue;  // dropped by stop(), which tells it
        }
        job->work();  // a posted job reports its own errors (the searches push an error event)
        release();
    }
}

void DeviceWorker::stop() {
    std::vector<std::shared_ptr<Job>> dropped;
    {
        std::lock_guard lock(mutex_);
        if (stopping_) return;
        stopping_ = true;
        for (auto& [slot, job] : slots_) dropped.push_back(job);
        for (auto& job : queue_) dropped.push_back(job);
        for (auto& job : dropped) job->superseded = true;
        slots_.clear();
        queue_.clear();
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
    {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [this] { return !busy_; });  // the running job (on a caller's thread) finishes
    }
    // The posted jobs the worker never ran are told so; run() callers see `superseded` and return false.
    for (auto& job : dropped)
        if (job->dropped) job->dropped();
}

}  // namespace vh::serve
