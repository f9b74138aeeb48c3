// The API boundary: internal exceptions become vishist::Error with the one-line message the CLI prints.
#pragma once
#include <exception>
#include <new>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include <vishist/types.hpp>

namespace vishist::detail {

template <typename F>
auto guarded(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const vishist::Error&) {
        throw;
    } catch (const vh::Error& e) {
        throw vishist::Error(e.what());
    } catch (const std::bad_alloc&) {
        throw vishist::Error("out of memory");
    } catch (const nlohmann::json::exception& e) {
        throw vishist::Error(std::string("malformed JSON: ") + e.what());
    }
}

}  // namespace vishist::detail
