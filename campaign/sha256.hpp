#pragma once
// SHA-256 (FIPS 180-4), only for run identities: no crypto library is among jamflow's
// dependencies, and a run id needs a stable, well-known hash, not secrecy.

#include <string>
#include <string_view>

namespace jamflow::campaign {

/// Lower-case hex digest (64 characters) of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace jamflow::campaign
