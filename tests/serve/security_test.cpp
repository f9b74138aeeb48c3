// The studio's gate as plain functions: the token's form and draw, the constant-time compare, Host and Origin.
#include <gtest/gtest.h>

#include <set>

#include "serve/security.hpp"

namespace vh::serve {
namespace {

TEST(Security, TokensAre128RandomBitsInHex) {
    std::set<std::string> seen;
    for (int i = 0; i < 64; ++i) {
        const std::string t = random_token();
        ASSERT_EQ(t.size(), 32u);
        EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos) << t;
        seen.insert(t);
    }
    EXPECT_EQ(seen.size(), 64u);  // a repeat among 64 draws of 128 bits would mean no randomness
}

TEST(Security, TokensCompareWhole) {
    EXPECT_TRUE(tokens_equal("0123abcd", "0123abcd"));
    EXPECT_FALSE(tokens_equal("0123abcd", "0123abce"));
    EXPECT_FALSE(tokens_equal("1123abcd", "0123abcd"));
    EXPECT_FALSE(tokens_equal("0123abc", "0123abcd"));
    EXPECT_FALSE(tokens_equal("0123abcd0", "0123abcd"));
    EXPECT_FALSE(tokens_equal("", "0123abcd"));
}

TEST(Security, OnlyLoopbackNamesWithThisPortAreAllowedHosts) {
    EXPECT_TRUE(allowed_host("127.0.0.1:8765", 8765));
    EXPECT_TRUE(allowed_host("localhost:8765", 8765));
    EXPECT_TRUE(allowed_host("LOCALHOST:8765", 8765));
    for (const char* host : {"127.0.0.1", "localhost", "127.0.0.1:8766", "127.0.0.1:87650", "127.0.0.1:08765", ":8765",
                             "127.0.0.2:8765", "localhost.attacker.example:8765", "attacker.example:8765",
                             "127.0.0.1.nip.io:8765", "[::1]:8765", "0.0.0.0:8765", "", "127.0.0.1:8765 "})
        EXPECT_FALSE(allowed_host(host, 8765)) << host;
    EXPECT_TRUE(allowed_origin("http://127.0.0.1:8765", 8765));
    EXPECT_TRUE(allowed_origin("http://localhost:8765", 8765));
    for (const char* origin : {"https://127.0.0.1:8765", "http://attacker.example:8765", "null", "", "http://127.0.0.1"})
        EXPECT_FALSE(allowed_origin(origin, 8765)) << origin;
}

}  // namespace
}  // namespace vh::serve
