// Internal: SHA-256 (FIPS 180-4), for the content hashes that results and
// plan files record, so a user can check them with `sha256sum`.
#pragma once

#include <string>

namespace plots::detail {

// The digest of `bytes` as 64 lowercase hex digits.
std::string sha256_hex(const std::string& bytes);

}  // namespace plots::detail
