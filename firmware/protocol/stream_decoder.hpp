// The mechanism both IMU decoders share: a fixed window over the incoming bytes and the
// push / poll / feed contract. A decoder derives from it and provides
//   bool scan(Item& out)   look at the window from its start: drop what cannot begin an
//                          item, return true with `out` filled when a whole good one is at
//                          the front (and remove it)
//   void skip_one()        drop the first byte and count it as skipped
// The window never grows past N bytes: scan always consumes a full window.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace stewart::protocol {

template <std::size_t N>
class ByteWindow {
 public:
  std::size_t size() const noexcept { return len_; }
  bool full() const noexcept { return len_ == N; }
  const std::uint8_t* data() const noexcept { return buf_; }
  std::uint8_t operator[](std::size_t i) const noexcept { return buf_[i]; }
  void push(std::uint8_t b) noexcept {
    if (len_ < N) buf_[len_++] = b;
  }
  void drop(std::size_t n) noexcept {
    if (n > len_) n = len_;
    std::memmove(buf_, buf_ + n, len_ - n);
    len_ -= n;
  }

 private:
  std::uint8_t buf_[N] = {};
  std::size_t len_ = 0;
};

template <class Derived, class Item, std::size_t N>
class StreamDecoder {
 public:
  // Feeds one byte; true with `out` filled when it completes an item. Dropping a broken
  // item can expose another already in the window: call poll until it returns false.
  bool push(std::uint8_t byte, Item& out) noexcept {
    if (window_.full()) self().skip_one();  // unreachable while scan keeps its contract
    window_.push(byte);
    return self().scan(out);
  }
  bool poll(Item& out) noexcept { return self().scan(out); }

  // Feeds a chunk of any size, calling sink(const Item&) for every item in order.
  template <class Sink>
  void feed(const std::uint8_t* data, std::size_t n, Sink&& sink) noexcept {
    Item item;
    for (std::size_t i = 0; i < n; ++i) {
      if (push(data[i], item)) sink(item);
      while (poll(item)) sink(item);
    }
  }

 protected:
  ByteWindow<N> window_;

 private:
  Derived& self() noexcept { return static_cast<Derived&>(*this); }
};

}  // namespace stewart::protocol
