// SPDX-License-Identifier: MIT
// A dense 3-D array indexed (i, j, k) with i fastest: storage for grid nodes, cells and faces.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace rollsim {

template <class T>
class Array3 {
 public:
  Array3() = default;
  Array3(int ni, int nj, int nk, const T& value)
      : ni_(ni), nj_(nj), nk_(nk), data_(checked_size(ni, nj, nk), value) {}

  int ni() const { return ni_; }
  int nj() const { return nj_; }
  int nk() const { return nk_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(ni_) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(nj_) * k);
  }
  T& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  const T& operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  auto begin() { return data_.begin(); }
  auto end() { return data_.end(); }
  auto begin() const { return data_.begin(); }
  auto end() const { return data_.end(); }

  bool operator==(const Array3& other) const = default;

 private:
  static std::size_t checked_size(int ni, int nj, int nk) {
    if (ni < 0 || nj < 0 || nk < 0) throw std::invalid_argument("Array3: negative dimension");
    return static_cast<std::size_t>(ni) * nj * nk;
  }

  int ni_ = 0;
  int nj_ = 0;
  int nk_ = 0;
  std::vector<T> data_;
};

}  // namespace rollsim
