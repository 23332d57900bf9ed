// Where a host tool keeps the platform's signing key, and how a new one is made: 64 hex
// digits in a file only its owner can read (bsp/posix/key_file.hpp reads it).
#pragma once

#include <cstdint>
#include <string>

#include "protocol/signed_command.hpp"

namespace stewart::station {

// $XDG_CONFIG_HOME/stewart/key, else $HOME/.config/stewart/key.
std::string default_key_path();
// A new key from the kernel's random source, written with mode 0600 (its folder made 0700
// when it is missing). Refuses to replace an existing file.
bool generate_key_file(const std::string& path, std::uint8_t (&key)[protocol::kKeySize], std::string& error);

}  // namespace stewart::station
