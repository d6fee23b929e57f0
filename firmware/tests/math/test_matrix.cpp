// SPDX-License-Identifier: MIT
#include "rover/math/matrix.h"

#include <gtest/gtest.h>

#include <cmath>

using rover::math::ColVec2;
using rover::math::ColVec3;
using rover::math::Mat;
using rover::math::Mat2;
using rover::math::Mat3;

namespace {

Mat3 make3(float a, float b, float c, float d, float e, float f, float g, float h, float i) {
  Mat3 m;
  m(0, 0) = a; m(0, 1) = b; m(0, 2) = c;
  m(1, 0) = d; m(1, 1) = e; m(1, 2) = f;
  m(2, 0) = g; m(2, 1) = h; m(2, 2) = i;
  return m;
}

Mat2 make2(float a, float b, float c, float d) {
  Mat2 m;
  m(0, 0) = a; m(0, 1) = b;
  m(1, 0) = c; m(1, 1) = d;
  return m;
}

// A symmetric positive-definite matrix with a spread of eigenvalues, like a covariance.
Mat3 spd3() { return make3(4.0f, 1.2f, -0.5f, 1.2f, 2.0f, 0.3f, -0.5f, 0.3f, 0.8f); }

template <uint8_t R, uint8_t C>
void expect_near(const Mat<R, C>& a, const Mat<R, C>& b, float tol) {
  for (uint8_t r = 0; r < R; ++r)
    for (uint8_t c = 0; c < C; ++c) EXPECT_NEAR(a(r, c), b(r, c), tol) << "at (" << int(r) << "," << int(c) << ")";
}

}  // namespace

TEST(Matrix, ZerosAndIdentity) {
  const Mat<2, 3> z = Mat<2, 3>::zeros();
  const Mat<2, 3> i = Mat<2, 3>::identity();
  for (uint8_t r = 0; r < 2; ++r)
    for (uint8_t c = 0; c < 3; ++c) {
      EXPECT_EQ(z(r, c), 0.0f);
      EXPECT_EQ(i(r, c), r == c ? 1.0f : 0.0f);
    }
  const float d[3] = {1.0f, 2.0f, 3.0f};
  const Mat3 dm = Mat3::diagonal(d);
  EXPECT_EQ(dm(1, 1), 2.0f);
  EXPECT_EQ(dm(0, 1), 0.0f);
}

TEST(Matrix, IdentityIsNeutralForProduct) {
  const Mat3 a = make3(1, 2, 3, 4, 5, 6, 7, 8, 10);
  expect_near(Mat3::identity() * a, a, 0.0f);
  expect_near(a * Mat3::identity(), a, 0.0f);
}

TEST(Matrix, RectangularProductKnownValues) {
  Mat<2, 3> a;
  a(0, 0) = 1; a(0, 1) = 2; a(0, 2) = 3;
  a(1, 0) = 4; a(1, 1) = 5; a(1, 2) = 6;
  const Mat<3, 2> b = a.transpose();
  const Mat2 p = a * b;  // a a^T
  EXPECT_EQ(p(0, 0), 14.0f);
  EXPECT_EQ(p(0, 1), 32.0f);
  EXPECT_EQ(p(1, 0), 32.0f);
  EXPECT_EQ(p(1, 1), 77.0f);
}

TEST(Matrix, TransposeOfProductIsReversedProductOfTransposes) {
  const Mat3 a = make3(1, -2, 0.5f, 3, 0, 1, -1, 2, 4);
  const Mat3 b = make3(0.3f, 2, -1, 1, 1, 0, 2, -3, 0.7f);
  expect_near((a * b).transpose(), b.transpose() * a.transpose(), 1e-5f);
}

TEST(Matrix, AddSubtractScale) {
  const Mat2 a = make2(1, 2, 3, 4);
  const Mat2 b = make2(0.5f, -1, 2, 0);
  expect_near(a + b, make2(1.5f, 1, 5, 4), 0.0f);
  expect_near(a - b, make2(0.5f, 3, 1, 4), 0.0f);
  expect_near(a * 2.0f, make2(2, 4, 6, 8), 0.0f);
  expect_near(2.0f * a, make2(2, 4, 6, 8), 0.0f);
  Mat2 c = a;
  c += b;
  c -= b;
  expect_near(c, a, 0.0f);
}

TEST(Matrix, Determinants) {
  EXPECT_FLOAT_EQ(rover::math::determinant(make2(1, 2, 3, 4)), -2.0f);
  EXPECT_FLOAT_EQ(rover::math::determinant(make3(1, 2, 3, 4, 5, 6, 7, 8, 10)), -3.0f);
  EXPECT_FLOAT_EQ(rover::math::trace(make3(1, 2, 3, 4, 5, 6, 7, 8, 10)), 16.0f);
}

TEST(Matrix, Inverse2x2TimesMatrixIsIdentity) {
  const Mat2 a = make2(3, 1.5f, -2, 0.25f);
  Mat2 inv;
  ASSERT_TRUE(rover::math::inverse(a, &inv));
  expect_near(inv * a, Mat2::identity(), 1e-6f);
  expect_near(a * inv, Mat2::identity(), 1e-6f);
}

TEST(Matrix, Inverse3x3TimesMatrixIsIdentity) {
  const Mat3 a = make3(2, -1, 0.5f, 0.3f, 4, 1, -1, 0.2f, 3);
  Mat3 inv;
  ASSERT_TRUE(rover::math::inverse(a, &inv));
  expect_near(inv * a, Mat3::identity(), 1e-6f);
  expect_near(a * inv, Mat3::identity(), 1e-6f);
}

TEST(Matrix, InverseOfSmallScaleMatrixWorks) {
  // Covariances in m^2 can be 1e-4; the singularity test is relative, not absolute.
  const Mat3 a = spd3() * 1e-4f;
  Mat3 inv;
  ASSERT_TRUE(rover::math::inverse(a, &inv));
  expect_near(inv * a, Mat3::identity(), 1e-5f);
}

TEST(Matrix, SingularInverseFailsAndLeavesOutputUntouched) {
  const Mat2 s2 = make2(1, 2, 2, 4);
  Mat2 out2 = make2(9, 9, 9, 9);
  EXPECT_FALSE(rover::math::inverse(s2, &out2));
  EXPECT_EQ(out2(0, 0), 9.0f);
  const Mat3 s3 = make3(1, 2, 3, 4, 5, 6, 7, 8, 9);  // rank 2
  Mat3 out3 = Mat3::identity();
  EXPECT_FALSE(rover::math::inverse(s3, &out3));
  EXPECT_EQ(out3(0, 0), 1.0f);
  EXPECT_FALSE(rover::math::inverse(Mat3::zeros(), &out3));
  Mat2 nan = make2(NAN, 0, 0, 1);
  EXPECT_FALSE(rover::math::inverse(nan, &out2));
}

TEST(Matrix, CholeskyReconstructsSpdMatrix) {
  const Mat3 a = spd3();
  Mat3 l;
  ASSERT_TRUE(rover::math::cholesky(a, &l));
  EXPECT_EQ(l(0, 1), 0.0f);
  EXPECT_EQ(l(0, 2), 0.0f);
  EXPECT_EQ(l(1, 2), 0.0f);
  EXPECT_GT(l(2, 2), 0.0f);
  expect_near(l * l.transpose(), a, 1e-5f);
}

TEST(Matrix, CholeskyRejectsIndefiniteAndSingular) {
  Mat3 l;
  EXPECT_FALSE(rover::math::cholesky(make3(1, 2, 0, 2, 1, 0, 0, 0, 1), &l));  // eigenvalue -1
  EXPECT_FALSE(rover::math::cholesky(Mat3::zeros(), &l));
  EXPECT_FALSE(rover::math::cholesky(make3(1, 1, 0, 1, 1, 0, 0, 0, 1), &l));  // semi-definite
}

TEST(Matrix, CholeskySolveMatchesInverse) {
  const Mat3 a = spd3();
  Mat<3, 2> b;
  b(0, 0) = 1; b(1, 0) = -2; b(2, 0) = 0.5f;
  b(0, 1) = 0; b(1, 1) = 3; b(2, 1) = -1;
  Mat<3, 2> x;
  ASSERT_TRUE(rover::math::cholesky_solve(a, b, &x));
  expect_near(a * x, b, 1e-5f);
  Mat3 inv;
  ASSERT_TRUE(rover::math::inverse(a, &inv));
  expect_near(x, inv * b, 1e-5f);
}

TEST(Matrix, MahalanobisMatchesInverseQuadraticForm) {
  const Mat2 s = make2(2.0f, 0.6f, 0.6f, 1.0f);
  ColVec2 nu;
  nu(0, 0) = 1.5f;
  nu(1, 0) = -0.7f;
  float d2 = 0.0f;
  ASSERT_TRUE(rover::math::mahalanobis_sq(s, nu, &d2));
  Mat2 inv;
  ASSERT_TRUE(rover::math::inverse(s, &inv));
  const float expected = (nu.transpose() * inv * nu)(0, 0);
  EXPECT_NEAR(d2, expected, 1e-5f);
  // Identity covariance: the squared Euclidean norm.
  ColVec3 v;
  v(0, 0) = 1; v(1, 0) = 2; v(2, 0) = 2;
  ASSERT_TRUE(rover::math::mahalanobis_sq(Mat3::identity(), v, &d2));
  EXPECT_FLOAT_EQ(d2, 9.0f);
}

TEST(Matrix, SymmetrizeAndSandwich) {
  Mat3 a = make3(1, 2, 3, 4, 5, 6, 7, 8, 9);
  rover::math::symmetrize(&a);
  expect_near(a, a.transpose(), 0.0f);
  EXPECT_EQ(a(0, 1), 3.0f);
  EXPECT_EQ(a(2, 0), 5.0f);
  Mat<2, 3> g;
  g(0, 0) = 1; g(0, 1) = 0; g(0, 2) = 2;
  g(1, 0) = -1; g(1, 1) = 3; g(1, 2) = 0.5f;
  const Mat2 s = rover::math::sandwich(g, spd3());
  expect_near(s, g * spd3() * g.transpose(), 1e-6f);
  expect_near(s, s.transpose(), 1e-6f);
}

TEST(Matrix, FiniteAndMaxAbs) {
  Mat2 a = make2(1, -5, 2, 3);
  EXPECT_TRUE(a.all_finite());
  EXPECT_EQ(a.max_abs(), 5.0f);
  a(1, 1) = INFINITY;
  EXPECT_FALSE(a.all_finite());
}
