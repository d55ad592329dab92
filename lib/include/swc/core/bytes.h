// swc/core/bytes.h — exact binary encoding of results, for journals and for messages between
// processes.
//
//   ByteWriter w;  w.put(outcome.t_final);  w.put(outcome.cls);  w.put(outcome.detail);
//   std::string bytes = std::move(w).str();
//   ByteReader r(bytes);  double t = r.get<double>();  auto c = r.get<RegionClass>();  ...
//   r.expect_end();
//
// Values are stored as their object representation (little-endian on every machine swc builds
// for): a double comes back with the same bits, NaN payloads and signed zeros included, so a
// table formatted from decoded results is byte-identical to one formatted from the originals.
// Supported: arithmetic types, enums, std::array of them, std::string (u64 length + bytes) and
// std::vector of any supported type (u64 count + elements). Reading past the end, or a length
// beyond what is left, throws std::runtime_error("truncated ...").
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace swc {

static_assert(std::endian::native == std::endian::little,
              "swc's byte encoding assumes a little-endian machine");

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      char b[sizeof(T)];
      std::memcpy(b, &v, sizeof(T));
      buf_.append(b, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(static_cast<std::uint64_t>(v.size()));
      buf_.append(v);
    } else if constexpr (is_array<T>::value) {
      for (const auto& e : v) put(e);
    } else {
      static_assert(is_vector<T>::value, "ByteWriter::put: unsupported type");
      put(static_cast<std::uint64_t>(v.size()));
      for (const auto& e : v) put(e);
    }
  }
  /// Raw bytes, no length prefix.
  void append(std::string_view bytes) { buf_.append(bytes); }
  std::size_t size() const { return buf_.size(); }
  const std::string& view() const { return buf_; }
  std::string str() && { return std::move(buf_); }

  template <class T>
  struct is_array : std::false_type {};
  template <class E, std::size_t N>
  struct is_array<std::array<E, N>> : std::true_type {};
  template <class T>
  struct is_vector : std::false_type {};
  template <class E, class A>
  struct is_vector<std::vector<E, A>> : std::true_type {};

 private:
  std::string buf_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : b_(bytes) {}

  template <class T>
  T get() {
    T v{};
    get(v);
    return v;
  }
  template <class T>
  void get(T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      need(sizeof(T));
      std::memcpy(&v, b_.data() + pos_, sizeof(T));
      pos_ += sizeof(T);
    } else if constexpr (std::is_same_v<T, std::string>) {
      const auto n = get<std::uint64_t>();
      need(n);
      v.assign(b_.data() + pos_, n);
      pos_ += n;
    } else if constexpr (ByteWriter::is_array<T>::value) {
      for (auto& e : v) get(e);
    } else {
      static_assert(ByteWriter::is_vector<T>::value, "ByteReader::get: unsupported type");
      const auto n = get<std::uint64_t>();
      if (n > remaining()) throw std::runtime_error("truncated bytes: vector length beyond end");
      v.clear();
      v.resize(n);
      for (auto& e : v) get(e);
    }
  }
  /// The next n bytes as they are.
  std::string_view take(std::size_t n) {
    need(n);
    const std::string_view s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t remaining() const { return b_.size() - pos_; }
  /// Throws std::runtime_error unless every byte was read.
  void expect_end() const {
    if (remaining() != 0) throw std::runtime_error("trailing bytes after the encoded value");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > remaining()) throw std::runtime_error("truncated bytes: value beyond end");
  }
  std::string_view b_;
  std::size_t pos_ = 0;
};

}  // namespace swc
