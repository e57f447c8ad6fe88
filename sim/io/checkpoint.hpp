#pragma once
// [SECTION] Archive: the binary reader/writer of a checkpoint (full run state for --restart).
// One call lists the fields of a state in one place for both directions:
//   template <class A> void checkpoint(A& a) { a(x_, y_, history_); }
// writes them with an Archive built by writer() and reads them back, in the same order, with
// one built by reader(bytes). Supported: arithmetic and enum values, std::string, std::array,
// std::vector, std::deque, std::pair and std::map of those, and any type with such a
// checkpoint() member. Trivially copyable elements of a vector are copied as one block, so the
// lattice populations go out at memcpy speed, bit for bit, in the run's precision.
// The format is the machine's own (little-endian x86-64 here): a checkpoint is for restarting
// on the same build, not an exchange format. Reading checks every length against the bytes
// left, so a truncated or corrupt file is an error, never a huge allocation.
#include <array>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace je::io {

class Archive {
 public:
  static Archive writer() { return Archive(false, {}); }
  static Archive reader(std::string bytes) { return Archive(true, std::move(bytes)); }

  bool reading() const { return reading_; }
  const std::string& bytes() const { return buf_; }
  std::size_t remaining() const { return buf_.size() - pos_; }

  template <class... T>
  void operator()(T&... v) {
    (item(v), ...);
  }
  // Const fields when writing (the state is not modified; reading needs a non-const object).
  template <class... T>
  void out(const T&... v) {
    (item(const_cast<T&>(v)), ...);
  }

  void raw(void* p, std::size_t n) {
    if (n == 0) return;
    if (!reading_) {
      buf_.append(static_cast<const char*>(p), n);
      return;
    }
    if (n > remaining()) throw std::runtime_error("checkpoint is truncated or corrupt (read past its end)");
    std::memcpy(p, buf_.data() + pos_, n);
    pos_ += n;
  }

 private:
  Archive(bool reading, std::string bytes) : reading_(reading), buf_(std::move(bytes)) {}

  // element count of a container; on reading checked against what is left (at least
  // min_bytes per element)
  std::size_t count(std::size_t n, std::size_t min_bytes) {
    std::uint64_t c = n;
    raw(&c, sizeof c);
    if (reading_ && min_bytes > 0 && c > remaining() / min_bytes)
      throw std::runtime_error("checkpoint is corrupt (a length larger than the file)");
    return std::size_t(c);
  }

  template <class T>
  void item(T& v) {
    if constexpr (requires { v.checkpoint(*this); }) {
      v.checkpoint(*this);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      raw(&v, sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      const std::size_t n = count(v.size(), 1);
      if (reading_) v.resize(n);
      raw(v.data(), n);
    } else if constexpr (requires { typename T::value_type; v.resize(0); v.data(); }) {  // std::vector
      using E = typename T::value_type;
      const std::size_t n = count(v.size(), std::is_trivially_copyable_v<E> ? sizeof(E) : 1);
      if (reading_) v.resize(n);
      if constexpr (std::is_trivially_copyable_v<E> && !requires(E e) { e.checkpoint(*this); })
        raw(v.data(), n * sizeof(E));
      else
        for (auto& e : v) item(e);
    } else if constexpr (requires { typename T::value_type; v.push_back(typename T::value_type{}); }) {  // deque
      const std::size_t n = count(v.size(), 1);
      if (reading_) v.resize(n);
      for (auto& e : v) item(e);
    } else if constexpr (requires { v.first; v.second; }) {
      item(v.first);
      item(v.second);
    } else if constexpr (requires { typename T::key_type; typename T::mapped_type; }) {  // std::map
      const std::size_t n = count(v.size(), 1);
      if (reading_) {
        v.clear();
        for (std::size_t k = 0; k < n; ++k) {
          typename T::key_type key{};
          item(key);
          item(v[key]);
        }
      } else {
        for (auto& [key, val] : v) {
          auto k = key;
          item(k);
          item(val);
        }
      }
    } else if constexpr (std::is_trivially_copyable_v<T>) {  // std::array, plain structs
      raw(&v, sizeof v);
    } else {
      static_assert(sizeof(T) == 0, "Archive: no way to write this type (give it a checkpoint() member)");
    }
  }

  bool reading_;
  std::string buf_;
  std::size_t pos_ = 0;
};

// FNV-1a, 64 bit (Fowler, Noll & Vo): the checksum of a checkpoint and the scene's fingerprint.
inline std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace je::io
