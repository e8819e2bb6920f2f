// Two pieces of work at once, for the long sequential passes of
// identification (the steady Kalman stretch, the ADF cross products, the
// Hampel scan) that split a record into two halves whose results are
// combined afterwards. Callers split by the record alone, never by the core
// count, so that results do not depend on the machine: with one core the
// halves simply run one after the other.
#pragma once

#include <exception>
#include <system_error>
#include <thread>

namespace gyrf::core {

// Runs first() and second() and returns when both are done: first() in a
// thread of its own where the machine has a second core (and a thread can be
// started), second() in the calling thread. An exception of either is
// rethrown here (the first's when both throw). Thread-safe as far as first
// and second are independent of each other.
template <typename First, typename Second>
void run_halves(First &&first, Second &&second)
{
    static const bool parallel = std::thread::hardware_concurrency() > 1;
    std::thread worker;
    std::exception_ptr failed;
    if (parallel) {
        try {
            worker = std::thread([&] {
                try {
                    first();
                } catch (...) {
                    failed = std::current_exception();
                }
            });
        } catch (const std::system_error &) {
            // no thread to be had: run it here below
        }
    }
    if (!worker.joinable()) {
        first();
        second();
        return;
    }
    try {
        second();
    } catch (...) {
        worker.join();
        if (failed)
            std::rethrow_exception(failed);
        throw;
    }
    worker.join();
    if (failed)
        std::rethrow_exception(failed);
}

} // namespace gyrf::core
