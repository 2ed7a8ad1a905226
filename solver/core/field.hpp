// SPDX-License-Identifier: MIT
// Field<T>: one value per cell of a structured block plus kGhost layers of ghost cells on each
// side, i fastest. Ghost cells carry the boundary conditions, so every face flux reads its
// stencil without special cases: cells are indexed -kGhost .. n + kGhost - 1 in each direction.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace rollsim {

template <class T>
class Field {
 public:
  static constexpr int kGhost = 2;  // the JST and MUSCL stencils reach two cells across a face

  Field() = default;
  Field(int ni, int nj, int nk, const T& value)
      : ni_(ni),
        nj_(nj),
        nk_(nk),
        stride_j_(ni + 2 * kGhost),
        stride_k_(static_cast<std::size_t>(ni + 2 * kGhost) * (nj + 2 * kGhost)),
        data_(checked_size(ni, nj, nk), value) {}

  int ni() const { return ni_; }
  int nj() const { return nj_; }
  int nk() const { return nk_; }

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i + kGhost) + stride_j_ * static_cast<std::size_t>(j + kGhost) +
           stride_k_ * static_cast<std::size_t>(k + kGhost);
  }
  T& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  const T& operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }

  // Distance in storage between neighbours in j and in k (i neighbours are adjacent).
  std::size_t stride_j() const { return stride_j_; }
  std::size_t stride_k() const { return stride_k_; }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::size_t size() const { return data_.size(); }

  bool operator==(const Field& other) const = default;

 private:
  static std::size_t checked_size(int ni, int nj, int nk) {
    if (ni < 1 || nj < 1 || nk < 1) throw std::invalid_argument("Field: dimension below 1");
    return static_cast<std::size_t>(ni + 2 * kGhost) * (nj + 2 * kGhost) * (nk + 2 * kGhost);
  }

  int ni_ = 0;
  int nj_ = 0;
  int nk_ = 0;
  std::size_t stride_j_ = 0;
  std::size_t stride_k_ = 0;
  std::vector<T> data_;
};

}  // namespace rollsim
