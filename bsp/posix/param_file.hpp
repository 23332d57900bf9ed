// The myRIO's parameter store: the firmware's image (runtime/param_store.hpp) in one file,
// by default /etc/stewart/params.bin. It holds the signing key, so it is root's alone
// (mode 0600), and a file that others may read is refused rather than trusted.
//
// A write never leaves a half-written file where the old one was, whatever moment the
// power goes: the image goes to PATH.tmp, is fsync'ed, renamed over PATH (atomic on one
// file system), and the folder is fsync'ed so that the rename itself is on the medium.
// After a cut the file is either the old image or the new one; a PATH.tmp left behind is
// ignored and overwritten by the next save.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::bsp::myrio {

inline constexpr const char* kDefaultParamPath = "/etc/stewart/params.bin";

enum class ParamFileRead { ok, missing, error };

// Reads the whole file (at most `size` bytes: a longer one is an error). On error, `error`
// says why. `n` receives the length on ok.
ParamFileRead read_param_file(const char* path, std::uint8_t* out, std::size_t size, std::size_t& n,
                              const char*& error) noexcept;

// Writes `data` atomically as above, mode 0600, creating the file's folder (mode 0700) if
// it is missing; false (and `error`) if any step failed, in which case the file at `path`
// is the one that was there before.
bool write_param_file(const char* path, const std::uint8_t* data, std::size_t n, const char*& error) noexcept;

}  // namespace stewart::bsp::myrio
