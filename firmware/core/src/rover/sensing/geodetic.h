// SPDX-License-Identifier: MIT
#pragma once
// Geodetic (latitude, longitude) <-> local ENU plane around an origin, MODEL.md section 12:
//   x = R_E cos(beta0) (lambda - lambda0),  y = R_E (beta - beta0),  R_E = 6 371 000 m.
// Positions are int32 in 1e-7 degree (1.1 cm of latitude). A float holds only 24 bits, i.e. about
// 0.5 m of longitude at 50 deg, so the differences to the origin are taken in integers first and
// only the (small) difference becomes a float: centimetre resolution within ~180 km of the origin.
// There is no seed variant: the seed report never gives its conversion (SEED_ERRATA.md item 26).
#include <stdint.h>

#include "rover/math/vec2.h"

namespace rover {
namespace sensing {

/// 1e-7 degree units per degree.
constexpr int32_t kE7PerDeg = 10000000;

/// A geodetic position on the WGS-84 ellipsoid (height not included).
struct GeoPoint {
  /// Latitude, north positive, in [-90e7, 90e7] [1e-7 deg].
  int32_t lat_e7{0};
  /// Longitude, east positive, in (-180e7, 180e7] [1e-7 deg].
  int32_t lon_e7{0};

  constexpr GeoPoint() = default;
  constexpr GeoPoint(int32_t lat, int32_t lon) : lat_e7(lat), lon_e7(lon) {}
};

struct GeodeticParams {
  /// Mean Earth radius R_E of MODEL.md section 12 [m].
  float earth_radius_m{6371000.0f};
  /// Origin latitude beta0; default = the seed's test site, 50.377799 deg N [1e-7 deg].
  int32_t origin_lat_e7{503777990};
  /// Origin longitude lambda0; default = the seed's test site, 4.126823 deg W [1e-7 deg].
  int32_t origin_lon_e7{-41268230};
};

/// Longitude difference a - b wrapped to (-180e7, 180e7], without int32 overflow [1e-7 deg].
int32_t lon_diff_e7(int32_t a_lon_e7, int32_t b_lon_e7);

/// Equirectangular projection of MODEL.md section 12 about a settable origin.
class GeodeticConverter {
 public:
  explicit GeodeticConverter(const GeodeticParams& params = GeodeticParams());

  /// Move the origin (beta0, lambda0); recomputes cos(beta0) [1e-7 deg].
  void set_origin(GeoPoint origin);
  /// Current origin [1e-7 deg].
  GeoPoint origin() const { return _origin; }

  /// Local ENU position (x East, y North) of p relative to the origin [m].
  math::Vec2 to_local(GeoPoint p) const;
  /// Inverse of to_local: geodetic position of a local ENU point [1e-7 deg], latitude clamped to +-90 deg.
  GeoPoint to_geodetic(math::Vec2 local_m) const;

  /// Metres of northing per 1e-7 deg of latitude, R_E pi / 180e7 [m].
  float north_m_per_e7() const { return _north_m_per_e7; }
  /// Metres of easting per 1e-7 deg of longitude at the origin, R_E cos(beta0) pi / 180e7 [m].
  float east_m_per_e7() const { return _east_m_per_e7; }
  const GeodeticParams& params() const { return _params; }

 private:
  GeodeticParams _params;
  GeoPoint _origin;
  float _north_m_per_e7{0.0f};
  float _east_m_per_e7{0.0f};
};

}  // namespace sensing
}  // namespace rover
