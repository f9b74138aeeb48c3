// The studio server's gate (docs/studio.md, Security): the per-run token, its constant-time check, the Host and
// Origin checks against DNS rebinding and cross-site requests.
#pragma once
#include <string>
#include <string_view>

namespace vh::serve {

// 128 bits from the kernel's CSPRNG (getrandom) as 32 lowercase hex digits; throws Error when none can be had.
std::string random_token();
// Equal strings, in time that depends on the lengths only (not on where they differ).
bool tokens_equal(std::string_view given, std::string_view expected);
// The Host header names this server: "127.0.0.1:PORT" or "localhost:PORT" (case-insensitive name, exact port).
// Anything else (another name that resolves here, a missing port) is refused: a DNS-rebinding page's requests
// carry its own host name.
bool allowed_host(std::string_view host, int port);
// An Origin header, when a browser sends one, is this server's: "http://" + an allowed host.
bool allowed_origin(std::string_view origin, int port);

}  // namespace vh::serve
