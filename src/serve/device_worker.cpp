// The studio's device worker (see device_worker.hpp).
#include "serve/device_worker.hpp"

namespace vh::serve {

DeviceWorker::DeviceWorker() : thread_([this] { loop(); }) {}

DeviceWorker::~DeviceWorker() { stop(); }

void DeviceWorker::drop(Job& job) {
    if (job.done) job.done->set_value(false);
    if (job.dropped) job.dropped();
}

bool DeviceWorker::run(const std::string& slot, std::function<void()> work) {
    auto done = std::make_shared<std::promise<bool>>();
    std::future<bool> result = done->get_future();
    {
        std::lock_guard lock(mutex_);
        if (stopping_) return false;
        Job job{next_order_++, std::move(work), {}, done};
        if (slot.empty()) {
            queue_.push_back(std::move(job));
        } else {
            auto it = slots_.find(slot);
            if (it != slots_.end()) {
                drop(it->second);  // superseded: the newer edit wins
                it->second = std::move(job);
            } else {
                slots_.emplace(slot, std::move(job));
            }
        }
    }
    wake_.notify_one();
    return result.get();
}

void DeviceWorker::post(std::function<void()> work, std::function<void()> dropped) {
    {
        std::lock_guard lock(mutex_);
        if (!stopping_) {
            queue_.push_back(Job{next_order_++, std::move(work), std::move(dropped), nullptr});
            dropped = nullptr;
        }
    }
    if (dropped) dropped();
    wake_.notify_one();
}

std::size_t DeviceWorker::waiting() const {
    std::lock_guard lock(mutex_);
    return slots_.size() + queue_.size();
}

void DeviceWorker::loop() {
    for (;;) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stopping_ || !slots_.empty() || !queue_.empty(); });
            if (stopping_) return;
            // The oldest waiting job, whether queued or in a slot.
            auto oldest = slots_.end();
            for (auto it = slots_.begin(); it != slots_.end(); ++it)
                if (oldest == slots_.end() || it->second.order < oldest->second.order) oldest = it;
            if (!queue_.empty() && (oldest == slots_.end() || queue_.front().order < oldest->second.order)) {
                job = std::move(queue_.front());
                queue_.pop_front();
            } else {
                job = std::move(oldest->second);
                slots_.erase(oldest);
            }
        }
        try {
            job.work();
            if (job.done) job.done->set_value(true);
        } catch (...) {
            if (job.done) job.done->set_exception(std::current_exception());
        }
    }
}

void DeviceWorker::stop() {
    std::map<std::string, Job> slots;
    std::deque<Job> queue;
    {
        std::lock_guard lock(mutex_);
        if (stopping_) return;
        stopping_ = true;
        slots.swap(slots_);
        queue.swap(queue_);
    }
    wake_.notify_all();
    for (auto& [slot, job] : slots) drop(job);
    for (Job& job : queue) drop(job);
    if (thread_.joinable()) thread_.join();
}

}  // namespace vh::serve
