// SPDX-License-Identifier: MIT
#include "rover/sensing/geodetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using rover::math::Vec2;
using rover::sensing::GeoPoint;
using rover::sensing::GeodeticConverter;
using rover::sensing::GeodeticParams;
using rover::sensing::lon_diff_e7;

namespace {

constexpr double kRe = 6371000.0;
constexpr double kPi = 3.14159265358979323846;

// MODEL.md section 12 evaluated in double: the reference the float code must match.
Vec2 reference(GeoPoint origin, GeoPoint p) {
  const double rad = kPi / 180.0 * 1e-7;
  double dlon = static_cast<double>(p.lon_e7) - static_cast<double>(origin.lon_e7);
  if (dlon > 180e7) dlon -= 360e7;
  if (dlon <= -180e7) dlon += 360e7;
  const double x = kRe * std::cos(origin.lat_e7 * rad) * dlon * rad;
  const double y = kRe * (static_cast<double>(p.lat_e7) - origin.lat_e7) * rad;
  return Vec2(static_cast<float>(x), static_cast<float>(y));
}

}  // namespace

TEST(GeodeticConverter, DefaultsAreModelRadiusAndSeedOrigin) {
  const GeodeticConverter g;
  EXPECT_EQ(g.params().earth_radius_m, 6371000.0f);
  EXPECT_EQ(g.origin().lat_e7, 503777990);
  EXPECT_EQ(g.origin().lon_e7, -41268230);
  const Vec2 o = g.to_local(g.origin());
  EXPECT_EQ(o.x, 0.0f);
  EXPECT_EQ(o.y, 0.0f);
}

TEST(GeodeticConverter, MatchesTheModelEquationInDouble) {
  GeodeticConverter g;
  const GeoPoint origins[] = {GeoPoint(503777990, -41268230), GeoPoint(-377847883, 1753148967),
                              GeoPoint(0, 0), GeoPoint(700000000, 1799999000)};
  for (const GeoPoint o : origins) {
    g.set_origin(o);
    for (int32_t dlat = -200000; dlat <= 200000; dlat += 40000) {      // +-2.2 km
      for (int32_t dlon = -300000; dlon <= 300000; dlon += 60000) {
        int64_t lon = static_cast<int64_t>(o.lon_e7) + dlon;
        if (lon > 1800000000) lon -= 3600000000LL;
        const GeoPoint p(o.lat_e7 + dlat, static_cast<int32_t>(lon));
        const Vec2 ref = reference(o, p);
        const Vec2 got = g.to_local(p);
        // Relative error of float arithmetic only (the difference is taken exactly in integers).
        EXPECT_NEAR(got.x, ref.x, 1e-6f * std::fabs(ref.x) + 1e-4f) << o.lat_e7 << " " << dlat << " " << dlon;
        EXPECT_NEAR(got.y, ref.y, 1e-6f * std::fabs(ref.y) + 1e-4f);
      }
    }
  }
}

TEST(GeodeticConverter, OneE7DegreeIsAboutOneCentimetre) {
  GeodeticConverter g;  // origin at 50.38 deg N
  const GeoPoint o = g.origin();
  // Latitude: R_E * pi / 180e7 = 1.1119 cm. Longitude: times cos(50.377799 deg) = 0.70912 cm.
  EXPECT_NEAR(g.to_local(GeoPoint(o.lat_e7 + 1, o.lon_e7)).y, 0.0111195f, 1e-7f);
  EXPECT_NEAR(g.to_local(GeoPoint(o.lat_e7, o.lon_e7 + 1)).x, 0.0070912f, 1e-7f);
  // Centimetre steps stay distinguishable 1 km from the origin, where a float latitude in degrees
  // could not even resolve 0.5 m.
  const GeoPoint far(o.lat_e7 + 89932, o.lon_e7 + 141020);  // ~1 km N, ~1 km E
  const Vec2 a = g.to_local(far);
  const Vec2 b = g.to_local(GeoPoint(far.lat_e7 + 1, far.lon_e7 + 1));
  EXPECT_NEAR(b.y - a.y, 0.0111195f, 2e-4f);
  EXPECT_NEAR(b.x - a.x, 0.0070912f, 2e-4f);
  EXPECT_NEAR(a.x, 1000.0f, 0.5f);
  EXPECT_NEAR(a.y, 1000.0f, 0.5f);
}

TEST(GeodeticConverter, AxesAreEastAndNorth) {
  GeodeticConverter g;
  const GeoPoint o = g.origin();
  EXPECT_GT(g.to_local(GeoPoint(o.lat_e7 + 1000, o.lon_e7)).y, 0.0f);
  EXPECT_LT(g.to_local(GeoPoint(o.lat_e7 - 1000, o.lon_e7)).y, 0.0f);
  EXPECT_GT(g.to_local(GeoPoint(o.lat_e7, o.lon_e7 + 1000)).x, 0.0f);   // east of origin (less west)
  EXPECT_LT(g.to_local(GeoPoint(o.lat_e7, o.lon_e7 - 1000)).x, 0.0f);
  EXPECT_EQ(g.to_local(GeoPoint(o.lat_e7 + 1000, o.lon_e7)).x, 0.0f);
}

TEST(GeodeticConverter, RoundTripsToTheNearestE7) {
  GeodeticConverter g;
  for (float x = -3000.0f; x <= 3000.0f; x += 250.0f) {
    for (float y = -3000.0f; y <= 3000.0f; y += 250.0f) {
      const GeoPoint p = g.to_geodetic(Vec2(x, y));
      const Vec2 back = g.to_local(p);
      // Rounding to 1e-7 deg is at most half a unit: 5.6 mm north, 3.6 mm east; float adds < 1 mm.
      EXPECT_NEAR(back.x, x, 0.0045f) << x << "," << y;
      EXPECT_NEAR(back.y, y, 0.0065f) << x << "," << y;
    }
  }
}

TEST(GeodeticConverter, WrapsAcrossTheAntimeridian) {
  GeodeticParams params;
  params.origin_lat_e7 = 0;
  params.origin_lon_e7 = 1799999000;  // 179.9999 deg E
  const GeodeticConverter g(params);
  // 179.9999 deg W is 0.0002 deg east of the origin, not 359.9998 deg west.
  const Vec2 v = g.to_local(GeoPoint(0, -1799999000));
  EXPECT_NEAR(v.x, 0.0002 * kPi / 180.0 * kRe, 1e-3);
  const GeoPoint back = g.to_geodetic(v);
  EXPECT_EQ(back.lon_e7, -1799999000);
  EXPECT_EQ(g.to_geodetic(Vec2(-v.x, 0.0f)).lon_e7, 1799997000);  // 0.0002 deg west of the origin
}

TEST(GeodeticConverter, LongitudeDifferenceNeverOverflows) {
  EXPECT_EQ(lon_diff_e7(1800000000, -1800000000), 0);
  EXPECT_EQ(lon_diff_e7(-1800000000, 1800000000), 0);
  EXPECT_EQ(lon_diff_e7(1799999999, -1799999999), -2);
  EXPECT_EQ(lon_diff_e7(-1799999999, 1799999999), 2);
  EXPECT_EQ(lon_diff_e7(1800000000, 0), 1800000000);
  EXPECT_EQ(lon_diff_e7(0, 1800000000), 1800000000);  // -180 is written +180
  EXPECT_EQ(lon_diff_e7(100, -100), 200);
  EXPECT_EQ(lon_diff_e7(INT32_MAX, INT32_MIN), 694967295);  // out of range: 2^32 - 1 - 3600e6
  EXPECT_EQ(lon_diff_e7(INT32_MIN, INT32_MAX), -694967295);
  for (int32_t a = -1800000000; a <= 1800000000; a += 123456789) {
    for (int32_t b = -1800000000; b <= 1800000000; b += 98765432) {
      const int32_t d = lon_diff_e7(a, b);
      EXPECT_GT(d, -1800000000);
      EXPECT_LE(d, 1800000000);
      const int64_t diff = static_cast<int64_t>(a) - b - d;
      EXPECT_EQ(diff % 3600000000LL, 0) << a << " " << b;
    }
  }
}

TEST(GeodeticConverter, SetOriginClampsLatitudeAndWrapsLongitude) {
  GeodeticConverter g;
  g.set_origin(GeoPoint(950000000, 1900000000));
  EXPECT_EQ(g.origin().lat_e7, 900000000);
  EXPECT_EQ(g.origin().lon_e7, -1700000000);  // 190 - 360 = -170 deg
  EXPECT_EQ(g.params().origin_lat_e7, 900000000);
  // At the pole east is undefined; the conversion stays finite.
  const Vec2 v = g.to_local(GeoPoint(899000000, 0));
  EXPECT_TRUE(std::isfinite(v.x));
  EXPECT_TRUE(std::isfinite(v.y));
  const GeoPoint p = g.to_geodetic(Vec2(1e9f, -1e9f));
  EXPECT_GE(p.lat_e7, -900000000);
  EXPECT_LE(p.lat_e7, 900000000);
  EXPECT_GT(p.lon_e7, -1800000000);
  EXPECT_LE(p.lon_e7, 1800000000);
  const GeoPoint q = g.to_geodetic(Vec2(NAN, NAN));
  EXPECT_EQ(q.lat_e7, 900000000);
}
