// Bytes of a backend's state for checkpoints (Backend::save / restore):
// raw bytes of trivially copyable values and vectors, read back with a
// bounds check.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace trayseg {

class BlobWriter {
 public:
  template <class T> void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T, class A> void put(const std::vector<T, A>& v) {
    put(std::uint64_t(v.size()));
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    bytes_.insert(bytes_.end(), p, p + sizeof(T) * v.size());
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class BlobReader {
 public:
  explicit BlobReader(const std::vector<std::uint8_t>& b) : b_(b) {}
  template <class T> void get(T& v) { copy(&v, sizeof(T)); }
  template <class T, class A> void get(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (b_.size() - pos_) / sizeof(T)) throw std::runtime_error("checkpoint blob: vector longer than the data");
    v.resize(n);
    copy(v.data(), sizeof(T) * n);
  }
  // Same as get, and the size must equal `n` (a state of another size is refused).
  template <class T, class A> void get_sized(std::vector<T, A>& v, std::size_t n) {
    get(v);
    if (v.size() != n) throw std::runtime_error("checkpoint blob: holds " + std::to_string(v.size()) +
                                                " discs, this backend has " + std::to_string(n));
  }
  void expect_end() const {
    if (pos_ != b_.size()) throw std::runtime_error("checkpoint blob: trailing bytes");
  }

 private:
  void copy(void* dst, std::size_t n) {
    if (n > b_.size() - pos_) throw std::runtime_error("checkpoint blob: truncated");
    if (n) std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
  }
  const std::vector<std::uint8_t>& b_;
  std::size_t pos_ = 0;
};

}  // namespace trayseg
