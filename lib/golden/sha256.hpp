// SHA-256 of a byte string, as 64 lower-case hex digits: the provenance of a
// golden file names its scene by path and by the digest of the scene's bytes.
// OpenSSL's EVP interface (Debian package libssl-dev) does the hashing.
#pragma once

#include <string>
#include <string_view>

namespace enrich::golden {

std::string sha256_hex(std::string_view bytes);

/// The bytes of a file (throws BadInput naming the path when it cannot be read).
std::string read_bytes(const std::string& path);

}  // namespace enrich::golden
