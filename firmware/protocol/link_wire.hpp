// How a message's fields travel (link_layout.hpp): a field goes on the wire as its C++ type
// says, so that a body is a list of member names and nothing else. The sizes come from here
// (link_messages.hpp); the writer and reader are the layout's own, against which the tests
// check the firmware's encoders and decoders byte for byte (link_messages.cpp keeps them
// written out: the image has little room and `make pil` counts their instructions), and
// from which the docs describe each field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "protocol/bytes.hpp"

namespace stewart::protocol::wire {

template <class T>
inline constexpr bool kIsScalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

// A struct field (ParamEntry, TimingField) travels as its field list: link_messages.hpp
// specialises Fields<S> with size, put and get generated from that list.
template <class S>
struct Fields;

template <class T>
constexpr std::size_t size() noexcept {
  if constexpr (std::is_array_v<T>) {
    return std::extent_v<T> * size<std::remove_extent_t<T>>();
  } else if constexpr (std::is_enum_v<T>) {
    return sizeof(std::underlying_type_t<T>);
  } else if constexpr (std::is_arithmetic_v<T>) {
    return sizeof(T);
  } else {
    return Fields<T>::size();
  }
}

template <class T>
void put(ByteWriter& w, const T& v) noexcept;
template <class T>
void get(ByteReader& r, T& v) noexcept;

// Arrays element by element.
template <class E>
void put_n(ByteWriter& w, const E* v, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) put(w, v[i]);
}
template <class E>
void get_n(ByteReader& r, E* v, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) get(r, v[i]);
}

template <class T>
void put(ByteWriter& w, const T& v) noexcept {
  if constexpr (std::is_array_v<T>) {
    put_n(w, &v[0], std::extent_v<T>);
  } else if constexpr (std::is_enum_v<T>) {
    put(w, static_cast<std::underlying_type_t<T>>(v));
  } else if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, char>) {
    w.u8(static_cast<std::uint8_t>(v));
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    w.u16(v);
  } else if constexpr (std::is_same_v<T, std::int16_t>) {
    w.i16(v);
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    w.u32(v);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    w.u64(v);
  } else if constexpr (std::is_same_v<T, float>) {
    w.f32(v);
  } else if constexpr (std::is_same_v<T, double>) {
    w.f64(v);
  } else {
    static_assert(!kIsScalar<T>, "a field of a type the link does not carry");
    Fields<T>::put(w, v);
  }
}

template <class T>
void get(ByteReader& r, T& v) noexcept {
  if constexpr (std::is_array_v<T>) {
    get_n(r, &v[0], std::extent_v<T>);
  } else if constexpr (std::is_enum_v<T>) {
    std::underlying_type_t<T> u{};
    get(r, u);
    v = static_cast<T>(u);
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    v = r.u8();
  } else if constexpr (std::is_same_v<T, char>) {
    v = static_cast<char>(r.u8());
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    v = r.u16();
  } else if constexpr (std::is_same_v<T, std::int16_t>) {
    v = r.i16();
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    v = r.u32();
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    v = r.u64();
  } else if constexpr (std::is_same_v<T, float>) {
    v = r.f32();
  } else if constexpr (std::is_same_v<T, double>) {
    v = r.f64();
  } else {
    static_assert(!kIsScalar<T>, "a field of a type the link does not carry");
    Fields<T>::get(r, v);
  }
}

// The wire name of a scalar type, for the docs: u8, u16, i16, u32, u64, f32, f64, char.
template <class T>
constexpr const char* name() noexcept {
  if constexpr (std::is_enum_v<T>) {
    return name<std::underlying_type_t<T>>();
  } else if constexpr (std::is_same_v<T, char>) {
    return "char";
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return "u8";
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    return "u16";
  } else if constexpr (std::is_same_v<T, std::int16_t>) {
    return "i16";
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return "u32";
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return "u64";
  } else if constexpr (std::is_same_v<T, float>) {
    return "f32";
  } else if constexpr (std::is_same_v<T, double>) {
    return "f64";
  } else {
    return nullptr;  // a struct: its own field list
  }
}

}  // namespace stewart::protocol::wire

// A body's size, writer and reader from its field list (link_layout.hpp): expanded where a
// pointer `msg` to the message and a ByteWriter `w` (or ByteReader `r`) are in scope, as in
//   constexpr std::size_t n = 0 STEWART_BODY_TELEMETRY(STEWART_WIRE_SIZE);
#define STEWART_WIRE_SIZE(member, doc) +::stewart::protocol::wire::size<decltype(msg->member)>()
#define STEWART_WIRE_PUT(member, doc) ::stewart::protocol::wire::put(w, msg->member);
#define STEWART_WIRE_GET(member, doc) ::stewart::protocol::wire::get(r, msg->member);
