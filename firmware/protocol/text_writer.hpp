// Bounded text output into a caller's buffer, for the one-line reports a board prints
// (no printf in firmware). Integers only; a line that does not fit is dropped whole.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

class TextWriter {
 public:
  TextWriter(char* out, std::size_t size) noexcept : out_(out), size_(out == nullptr ? 0 : size) {}

  TextWriter& text(const char* s) noexcept {
    for (std::size_t i = 0; s[i] != '\0' && i < size_; ++i) put(s[i]);
    return *this;
  }
  TextWriter& decimal(std::uint32_t v) noexcept {
    char digits[10];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10U);
      v /= 10U;
    } while (v != 0U && n < 10);
    while (n > 0) put(digits[--n]);
    return *this;
  }
  TextWriter& hex32(std::uint32_t v) noexcept {
    text("0x");
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xFU]);
    return *this;
  }
  // NUL-terminates and returns the length, or 0 (and an empty string) if it did not fit.
  std::size_t finish() noexcept {
    if (size_ == 0) return 0;
    if (overflow_) {
      out_[0] = '\0';
      return 0;
    }
    out_[len_] = '\0';
    return len_;
  }

 private:
  void put(char c) noexcept {
    if (len_ + 1 < size_) {
      out_[len_++] = c;
    } else {
      overflow_ = true;
    }
  }
  char* out_;
  std::size_t size_;
  std::size_t len_ = 0;
  bool overflow_ = false;
};

}  // namespace stewart::protocol
