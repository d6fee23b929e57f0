// SPDX-License-Identifier: MIT
#include "rover/sensing/geodetic.h"

#include <math.h>

#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace sensing {

namespace {

constexpr int32_t kHalfTurnE7 = 180 * kE7PerDeg;
constexpr int32_t kQuarterTurnE7 = 90 * kE7PerDeg;
constexpr uint32_t kFullTurnE7 = 3600000000u;
constexpr float kRadPerE7 = math::kRadPerDeg * 1e-7f;
// Below this cos(beta0) (within ~0.2 m of a pole) longitude is meaningless; avoid dividing by ~0.
constexpr float kMinCosLat = 1e-7f;

// NaN compares false and would make the cast undefined, hence the explicit finite check.
int32_t round_to_e7(float v, int32_t limit) {
  const float lim = static_cast<float>(limit);
  if (!util::is_finite(v)) return 0;
  if (v >= lim) return limit;
  if (v <= -lim) return -limit;
  return static_cast<int32_t>(v + (v >= 0.0f ? 0.5f : -0.5f));
}

int32_t clamp_lat_e7(int32_t lat_e7) { return util::clamp(lat_e7, -kQuarterTurnE7, kQuarterTurnE7); }

}  // namespace

int32_t lon_diff_e7(int32_t a_lon_e7, int32_t b_lon_e7) {
  // Unsigned arithmetic is exact modulo 2^32, and |a - b| < 2^32 always; the result is then
  // brought to one turn without ever forming an int32 that could overflow.
  if (a_lon_e7 >= b_lon_e7) {
    uint32_t d = static_cast<uint32_t>(a_lon_e7) - static_cast<uint32_t>(b_lon_e7);
    if (d >= kFullTurnE7) d -= kFullTurnE7;
    if (d > static_cast<uint32_t>(kHalfTurnE7)) return -static_cast<int32_t>(kFullTurnE7 - d);
    return static_cast<int32_t>(d);
  }
  uint32_t d = static_cast<uint32_t>(b_lon_e7) - static_cast<uint32_t>(a_lon_e7);
  if (d >= kFullTurnE7) d -= kFullTurnE7;
  if (d >= static_cast<uint32_t>(kHalfTurnE7)) return static_cast<int32_t>(kFullTurnE7 - d);
  return -static_cast<int32_t>(d);
}

GeodeticConverter::GeodeticConverter(const GeodeticParams& params) : _params(params) {
  set_origin(GeoPoint(params.origin_lat_e7, params.origin_lon_e7));
}

void GeodeticConverter::set_origin(GeoPoint origin) {
  _origin = GeoPoint(clamp_lat_e7(origin.lat_e7), lon_diff_e7(origin.lon_e7, 0));
  _params.origin_lat_e7 = _origin.lat_e7;
  _params.origin_lon_e7 = _origin.lon_e7;
  // cos(beta0) is only a scale factor: the float rounding of beta0 (~5e-6 deg) changes it by < 1e-7.
  const float cos_lat = cosf(static_cast<float>(_origin.lat_e7) * kRadPerE7);
  _north_m_per_e7 = _params.earth_radius_m * kRadPerE7;
  _east_m_per_e7 = _north_m_per_e7 * util::max_of(cos_lat, kMinCosLat);
}

math::Vec2 GeodeticConverter::to_local(GeoPoint p) const {
  // Both operands are within +-90e7 after clamping, so the integer difference cannot overflow;
  // a difference below 2^24 (~186 km) converts to float exactly.
  const int32_t dlat_e7 = clamp_lat_e7(p.lat_e7) - _origin.lat_e7;
  const int32_t dlon_e7 = lon_diff_e7(p.lon_e7, _origin.lon_e7);
  return math::Vec2(static_cast<float>(dlon_e7) * _east_m_per_e7,
                    static_cast<float>(dlat_e7) * _north_m_per_e7);
}

GeoPoint GeodeticConverter::to_geodetic(math::Vec2 local_m) const {
  const int32_t dlat_e7 = round_to_e7(local_m.y / _north_m_per_e7, kHalfTurnE7);
  const int32_t dlon_e7 = round_to_e7(local_m.x / _east_m_per_e7, kHalfTurnE7);
  // Latitude: both terms within +-180e7, the sum within int32; clamp to the pole.
  const int32_t lat_e7 = clamp_lat_e7(_origin.lat_e7 + dlat_e7);
  // Longitude: lon0 + dlon may leave (-180e7, 180e7]; wrap it without overflowing int32.
  const int32_t lon0 = _origin.lon_e7;
  int32_t lon_e7;
  if (dlon_e7 > 0 && lon0 > kHalfTurnE7 - dlon_e7) {
    lon_e7 = (lon0 - kHalfTurnE7) + (dlon_e7 - kHalfTurnE7);
  } else if (dlon_e7 < 0 && lon0 <= -kHalfTurnE7 - dlon_e7) {
    lon_e7 = (lon0 + kHalfTurnE7) + (dlon_e7 + kHalfTurnE7);
  } else {
    lon_e7 = lon0 + dlon_e7;
  }
  return GeoPoint(lat_e7, lon_e7);
}

}  // namespace sensing
}  // namespace rover
