// SPDX-License-Identifier: MIT
#pragma once
// Small fixed-size float matrices for the observers (KF 2x2, EKF 3x3): size in the type, storage
// on the stack, no heap, loops only (no recursion). Row-major, element (r, c) is data[r][c].
// Solves of symmetric positive-definite systems use Cholesky (stable for covariances); the
// closed-form 2x2/3x3 inverses are for general small matrices and tests.
#include <float.h>
#include <math.h>
#include <stdint.h>

namespace rover {
namespace math {

template <uint8_t R, uint8_t C>
struct Mat {
  static_assert(R > 0 && C > 0, "empty matrix");
  static constexpr uint8_t kRows = R;
  static constexpr uint8_t kCols = C;

  float data[R][C];

  /// All zeros.
  static Mat zeros() {
    Mat m;
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) m.data[r][c] = 0.0f;
    return m;
  }
  /// Ones on the diagonal (for non-square: the leading diagonal), zeros elsewhere.
  static Mat identity() {
    Mat m = zeros();
    for (uint8_t i = 0; i < R && i < C; ++i) m.data[i][i] = 1.0f;
    return m;
  }
  /// Diagonal matrix from an array of min(R, C) values.
  static Mat diagonal(const float* d) {
    Mat m = zeros();
    for (uint8_t i = 0; i < R && i < C; ++i) m.data[i][i] = d[i];
    return m;
  }

  float& operator()(uint8_t r, uint8_t c) { return data[r][c]; }
  float operator()(uint8_t r, uint8_t c) const { return data[r][c]; }

  Mat<C, R> transpose() const {
    Mat<C, R> t;
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) t.data[c][r] = data[r][c];
    return t;
  }

  Mat operator+(const Mat& o) const {
    Mat s;
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) s.data[r][c] = data[r][c] + o.data[r][c];
    return s;
  }
  Mat operator-(const Mat& o) const {
    Mat s;
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) s.data[r][c] = data[r][c] - o.data[r][c];
    return s;
  }
  Mat operator*(float k) const {
    Mat s;
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) s.data[r][c] = data[r][c] * k;
    return s;
  }
  Mat& operator+=(const Mat& o) {
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) data[r][c] += o.data[r][c];
    return *this;
  }
  Mat& operator-=(const Mat& o) {
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) data[r][c] -= o.data[r][c];
    return *this;
  }

  /// Matrix product (R x C) * (C x K).
  template <uint8_t K>
  Mat<R, K> operator*(const Mat<C, K>& o) const {
    Mat<R, K> p;
    for (uint8_t r = 0; r < R; ++r) {
      for (uint8_t k = 0; k < K; ++k) {
        float acc = 0.0f;
        for (uint8_t c = 0; c < C; ++c) acc += data[r][c] * o.data[c][k];
        p.data[r][k] = acc;
      }
    }
    return p;
  }

  /// Largest absolute element (a cheap scale for tolerances).
  float max_abs() const {
    float m = 0.0f;
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c) {
        const float a = fabsf(data[r][c]);
        if (a > m) m = a;
      }
    return m;
  }
  /// True when every element is finite.
  bool all_finite() const {
    for (uint8_t r = 0; r < R; ++r)
      for (uint8_t c = 0; c < C; ++c)
        if (isnan(data[r][c]) || isinf(data[r][c])) return false;
    return true;
  }
};

template <uint8_t R, uint8_t C>
inline Mat<R, C> operator*(float k, const Mat<R, C>& m) { return m * k; }

using Mat2 = Mat<2, 2>;
using Mat3 = Mat<3, 3>;
using ColVec2 = Mat<2, 1>;
using ColVec3 = Mat<3, 1>;

/// Sum of the diagonal.
template <uint8_t N>
inline float trace(const Mat<N, N>& a) {
  float t = 0.0f;
  for (uint8_t i = 0; i < N; ++i) t += a.data[i][i];
  return t;
}

/// Replace a by (a + a^T)/2: covariance updates drift from symmetry by rounding.
template <uint8_t N>
inline void symmetrize(Mat<N, N>* a) {
  for (uint8_t r = 0; r < N; ++r)
    for (uint8_t c = static_cast<uint8_t>(r + 1); c < N; ++c) {
      const float m = 0.5f * (a->data[r][c] + a->data[c][r]);
      a->data[r][c] = m;
      a->data[c][r] = m;
    }
}

/// a * b * a^T (the covariance propagation), N x N result from (N x M), (M x M).
template <uint8_t N, uint8_t M>
inline Mat<N, N> sandwich(const Mat<N, M>& a, const Mat<M, M>& b) {
  return a * b * a.transpose();
}

inline float determinant(const Mat2& a) { return a.data[0][0] * a.data[1][1] - a.data[0][1] * a.data[1][0]; }

inline float determinant(const Mat3& a) {
  const float(&m)[3][3] = a.data;
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

namespace detail {
// A determinant is treated as zero when it is below this fraction of scale^N: the matrix is then
// singular to float precision and its inverse would be noise.
constexpr float kSingularRelTol = 1e-6f;

inline bool det_usable(float det, float scale, uint8_t n) {
  if (isnan(det) || isinf(det)) return false;
  float s = 1.0f;
  for (uint8_t i = 0; i < n; ++i) s *= scale;
  return fabsf(det) > kSingularRelTol * s && fabsf(det) > FLT_MIN;
}
}  // namespace detail

/// Inverse of a 2x2 by the adjugate; false (and *out untouched) when singular to float precision.
inline bool inverse(const Mat2& a, Mat2* out) {
  const float det = determinant(a);
  if (!detail::det_usable(det, a.max_abs(), 2)) return false;
  const float k = 1.0f / det;
  Mat2 inv;
  inv.data[0][0] = a.data[1][1] * k;
  inv.data[0][1] = -a.data[0][1] * k;
  inv.data[1][0] = -a.data[1][0] * k;
  inv.data[1][1] = a.data[0][0] * k;
  *out = inv;
  return true;
}

/// Inverse of a 3x3 by the adjugate; false (and *out untouched) when singular to float precision.
inline bool inverse(const Mat3& a, Mat3* out) {
  const float det = determinant(a);
  if (!detail::det_usable(det, a.max_abs(), 3)) return false;
  const float k = 1.0f / det;
  const float(&m)[3][3] = a.data;
  Mat3 inv;
  inv.data[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * k;
  inv.data[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * k;
  inv.data[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * k;
  inv.data[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) * k;
  inv.data[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * k;
  inv.data[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * k;
  inv.data[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * k;
  inv.data[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * k;
  inv.data[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * k;
  *out = inv;
  return true;
}

/// Lower-triangular L with L L^T = a, for symmetric positive-definite a (only the lower triangle
/// of a is read). False when a pivot is not positive (a is not PD to float precision).
template <uint8_t N>
inline bool cholesky(const Mat<N, N>& a, Mat<N, N>* l_out) {
  // Row by row (Cholesky-Banachiewicz): every index stays below the row being built.
  Mat<N, N> l = Mat<N, N>::zeros();
  for (uint8_t i = 0; i < N; ++i) {
    for (uint8_t j = 0; j <= i; ++j) {
      float s = a.data[i][j];
      for (uint8_t k = 0; k < j; ++k) s -= l.data[i][k] * l.data[j][k];
      if (i == j) {
        if (!(s > 0.0f) || isinf(s)) return false;
        l.data[i][i] = sqrtf(s);
      } else {
        l.data[i][j] = s / l.data[j][j];
      }
    }
  }
  *l_out = l;
  return true;
}

/// Solve L y = b (forward substitution) for a lower-triangular L with non-zero diagonal.
template <uint8_t N, uint8_t K>
inline Mat<N, K> forward_substitute(const Mat<N, N>& l, const Mat<N, K>& b) {
  Mat<N, K> y;
  for (uint8_t k = 0; k < K; ++k) {
    for (uint8_t i = 0; i < N; ++i) {
      float s = b.data[i][k];
      for (uint8_t j = 0; j < i; ++j) s -= l.data[i][j] * y.data[j][k];
      y.data[i][k] = s / l.data[i][i];
    }
  }
  return y;
}

/// Solve L^T x = y (back substitution) for a lower-triangular L with non-zero diagonal.
template <uint8_t N, uint8_t K>
inline Mat<N, K> back_substitute_transposed(const Mat<N, N>& l, const Mat<N, K>& y) {
  Mat<N, K> x;
  for (uint8_t k = 0; k < K; ++k) {
    for (uint8_t ii = N; ii > 0; --ii) {
      const uint8_t i = static_cast<uint8_t>(ii - 1);
      float s = y.data[i][k];
      for (uint8_t j = static_cast<uint8_t>(i + 1); j < N; ++j) s -= l.data[j][i] * x.data[j][k];
      x.data[i][k] = s / l.data[i][i];
    }
  }
  return x;
}

/// Solve a x = b for symmetric positive-definite a; false (and *x untouched) if a is not PD.
template <uint8_t N, uint8_t K>
inline bool cholesky_solve(const Mat<N, N>& a, const Mat<N, K>& b, Mat<N, K>* x) {
  Mat<N, N> l;
  if (!cholesky(a, &l)) return false;
  *x = back_substitute_transposed(l, forward_substitute(l, b));
  return true;
}

/// Solve (L L^T) x = b from the Cholesky factor l of cholesky(): one reciprocal per row instead of
/// a division per element (a float division costs about four multiplications on the AVR).
template <uint8_t N, uint8_t K>
inline Mat<N, K> cholesky_solve_factored(const Mat<N, N>& l, const Mat<N, K>& b) {
  float inv[N];
  for (uint8_t i = 0; i < N; ++i) inv[i] = 1.0f / l.data[i][i];
  Mat<N, K> y;
  for (uint8_t k = 0; k < K; ++k) {
    for (uint8_t i = 0; i < N; ++i) {
      float s = b.data[i][k];
      for (uint8_t j = 0; j < i; ++j) s -= l.data[i][j] * y.data[j][k];
      y.data[i][k] = s * inv[i];
    }
  }
  Mat<N, K> x;
  for (uint8_t k = 0; k < K; ++k) {
    for (uint8_t ii = N; ii > 0; --ii) {
      const uint8_t i = static_cast<uint8_t>(ii - 1);
      float s = y.data[i][k];
      for (uint8_t j = static_cast<uint8_t>(i + 1); j < N; ++j) s -= l.data[j][i] * x.data[j][k];
      x.data[i][k] = s * inv[i];
    }
  }
  return x;
}

/// Squared Mahalanobis norm nu^T (L L^T)^-1 nu from the Cholesky factor l of cholesky().
template <uint8_t N>
inline float mahalanobis_sq_factored(const Mat<N, N>& l, const Mat<N, 1>& nu) {
  const Mat<N, 1> y = forward_substitute(l, nu);
  float s = 0.0f;
  for (uint8_t i = 0; i < N; ++i) s += y.data[i][0] * y.data[i][0];
  return s;
}

/// Squared Mahalanobis norm nu^T a^-1 nu for SPD a; false if a is not PD.
template <uint8_t N>
inline bool mahalanobis_sq(const Mat<N, N>& a, const Mat<N, 1>& nu, float* d2) {
  Mat<N, N> l;
  if (!cholesky(a, &l)) return false;
  const Mat<N, 1> y = forward_substitute(l, nu);
  float s = 0.0f;
  for (uint8_t i = 0; i < N; ++i) s += y.data[i][0] * y.data[i][0];
  *d2 = s;
  return true;
}

}  // namespace math
}  // namespace rover
