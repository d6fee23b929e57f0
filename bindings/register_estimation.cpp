// SPDX-License-Identifier: MIT
// Bindings of firmware/core estimation (heading fusion, dead reckoning, KF on (x, y), EKF on
// (x, y, phi), GPS locator) as megarover._core.estimation. Translation only. Enum values drop the
// C++ `k` and are snake_case (kSeed -> seed, kDefault -> default), as in the other bindings;
// covariance matrices are returned as lists of rows (np.array(kf.covariance()) gives the matrix);
// displacements are (dx_m, dy_m) tuples. Each class also carries its Params and Variant types as
// class attributes (Ekf.Params is EkfParams), like the C++ aliases.
#include <nanobind/stl/array.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <string>
#include <tuple>
#include <vector>

#include "helpers.h"
#include "register.h"
#include "rover/estimation/dead_reckoning.h"
#include "rover/estimation/ekf.h"
#include "rover/estimation/gps_locator.h"
#include "rover/estimation/heading_fusion.h"
#include "rover/estimation/kalman_xy.h"
#include "rover/estimation/observer.h"
#include "rover/math/matrix.h"

namespace nb = nanobind;
using namespace rover::estimation;

namespace {

template <uint8_t N>
std::vector<std::vector<float>> rows_of(const rover::math::Mat<N, N>& m) {
  std::vector<std::vector<float>> out(N, std::vector<float>(N));
  for (uint8_t r = 0; r < N; ++r)
    for (uint8_t c = 0; c < N; ++c) out[r][c] = m(r, c);
  return out;
}

// One field list per struct drives its attributes and __repr__ (helpers.h).
#define ROVER_POSE(X, T) X(T, x_m) X(T, y_m) X(T, yaw_rad)
#define ROVER_OBSERVER_STATUS(X, T) \
  X(T, gps_accepted) X(T, gps_rejected) X(T, heading_accepted) X(T, heading_rejected) X(T, gps_resets) \
      X(T, heading_resets)
#define ROVER_HEADING_FUSION_STATUS(X, T) \
  X(T, compass_accepted) X(T, compass_rejected) X(T, compass_invalid) X(T, reopened) X(T, last_accepted)
#define ROVER_HEADING_FUSION_PARAMS(X, T)                                                                     \
  X(T, variant) X(T, gyro_deadband_rad_s) X(T, gate_rad) X(T, yaw_gain_per_s) X(T, bias_gain_per_s2)          \
  X(T, max_bias_rad_s) X(T, initial_bias_rad_s) X(T, reopen_after_s) X(T, reopen_spread_rad)                  \
  X(T, init_from_compass)
#define ROVER_DEAD_RECKONING_PARAMS(X, T) X(T, variant)
#define ROVER_KALMAN_XY_PARAMS(X, T)                                                                        \
  X(T, variant) X(T, sigma_v_m_s) X(T, sigma_yaw_rad) X(T, q_floor_m2_s) X(T, gps_sigma_m) X(T, gate_chi2) \
  X(T, reset_after_s) X(T, initial_sigma_m)
#define ROVER_EKF_PARAMS(X, T)                                                                                \
  X(T, variant) X(T, sigma_v_m_s) X(T, sigma_gyro_rad_s) X(T, q_pos_m2_s) X(T, q_yaw_rad2_s) X(T, gps_sigma_m) \
  X(T, heading_sigma_rad) X(T, gate) X(T, gps_reset_after_s) X(T, heading_reset_after_s)                     \
  X(T, initial_sigma_m) X(T, initial_sigma_yaw_rad)
#define ROVER_GPS_LOCATOR_PARAMS(X, T) \
  X(T, variant) X(T, window_samples) X(T, gate_m) X(T, gate_min_samples) X(T, reacquire_after)

template <typename Enum>
void bind_variant(nb::module_& s, const char* name) {
  nb::enum_<Enum>(s, name).value("seed", Enum::kSeed).value("default", Enum::kDefault);
}

// The parameter sets of the two variants, as static methods.
template <class Estimator>
void def_param_sets(nb::class_<Estimator>& cls) {
  cls.def_static("default_params", &Estimator::default_params).def_static("seed_params", &Estimator::seed_params);
}

// What the four position observers share (observer.h: the same method names, no base class):
// the (params, initial pose) constructor, the parameter sets, predict and the two updates.
template <class Observer>
void def_observer(nb::class_<Observer>& cls) {
  using Params = typename Observer::Params;
  cls.def(nb::init<const Params&, const Pose&>(), nb::arg("params") = Params(), nb::arg("initial") = Pose());
  def_param_sets(cls);
  cls.def("predict", &Observer::predict, nb::arg("v_m_s"), nb::arg("yaw_rate_rad_s"), nb::arg("dt_s"))
      .def("update_gps", &Observer::update_gps, nb::arg("x_m"), nb::arg("y_m"), nb::arg("sigma_m") = 0.0f)
      .def("update_heading", &Observer::update_heading, nb::arg("yaw_rad"), nb::arg("sigma_rad") = 0.0f);
}

// Every estimator ends with status() and params() snapshots and carries the C++ aliases Params
// and Variant as class attributes (both types are registered before the class).
template <class Estimator>
void def_status_and_aliases(nb::class_<Estimator>& cls) {
  cls.def("status", &Estimator::status, nb::rv_policy::copy).def("params", &Estimator::params, nb::rv_policy::copy);
  cls.attr("Params") = nb::type<typename Estimator::Params>();
  cls.attr("Variant") = nb::type<typename Estimator::Variant>();
}

void bind_common(nb::module_& s) {
  ROVER_BIND_STRUCT(s, Pose, ROVER_POSE)
      .def(
          "__init__",
          [](Pose* p, float x_m, float y_m, float yaw_rad) {
            new (p) Pose();
            p->x_m = x_m;
            p->y_m = y_m;
            p->yaw_rad = yaw_rad;
          },
          nb::arg("x_m"), nb::arg("y_m"), nb::arg("yaw_rad") = 0.0f);
  ROVER_BIND_STRUCT(s, ObserverStatus, ROVER_OBSERVER_STATUS);
  s.attr("CHI2_GATE_99_DIM1") = kChi2Gate99Dim1;
  s.attr("CHI2_GATE_99_DIM2") = kChi2Gate99Dim2;
  s.attr("CHI2_GATE_99_DIM3") = kChi2Gate99Dim3;
  s.def("chi2_gate_99", &chi2_gate_99, nb::arg("dim"), "99 % chi-square quantile for dim 1..3.");
  s.def("gps_sigma_from_hdop", &gps_sigma_from_hdop, nb::arg("hdop"), nb::arg("uere_m"),
        "Horizontal 1-sigma per axis, hdop * uere_m [m].");
  s.def("odometry_speed_m_s", &odometry_speed_m_s, nb::arg("v_left_m_s"), nb::arg("v_right_m_s"),
        "Mean tread speed (v_l + v_r)/2 [m/s].");
  s.def("odometry_yaw_rate_rad_s", &odometry_yaw_rate_rad_s, nb::arg("v_left_m_s"), nb::arg("v_right_m_s"),
        nb::arg("alpha"), nb::arg("track_m"), "Yaw rate (v_r - v_l)/(alpha B) [rad/s, CCW+].");
  s.def(
      "arc_step",
      [](float yaw_rad, float v_m_s, float yaw_rate_rad_s, float dt_s) {
        float dx = 0.0f, dy = 0.0f;
        arc_step(yaw_rad, v_m_s, yaw_rate_rad_s, dt_s, &dx, &dy);
        return std::make_tuple(dx, dy);
      },
      nb::arg("yaw_rad"), nb::arg("v_m_s"), nb::arg("yaw_rate_rad_s"), nb::arg("dt_s"),
      "Exact-arc displacement (dx_m, dy_m) over one step from the start heading.");
}

void bind_heading_fusion(nb::module_& s) {
  bind_variant<HeadingFusionVariant>(s, "HeadingFusionVariant");
  ROVER_BIND_STRUCT(s, HeadingFusionParams, ROVER_HEADING_FUSION_PARAMS);
  ROVER_BIND_STRUCT(s, HeadingFusionStatus, ROVER_HEADING_FUSION_STATUS);
  nb::class_<HeadingFusion> cls(s, "HeadingFusion",
                                "Gyro + compass heading: gated complementary filter with bias, or the seed's rule.");
  cls.def(nb::init<const HeadingFusionParams&>(), nb::arg("params") = HeadingFusionParams());
  def_param_sets(cls);
  cls.def("step", &HeadingFusion::step, nb::arg("gyro_rate_rad_s"), nb::arg("compass_yaw_rad"),
          nb::arg("compass_valid"), nb::arg("dt_s"), "One step; returns the fused yaw [rad].")
      .def("reset", &HeadingFusion::reset, nb::arg("yaw_rad"))
      .def("clear", &HeadingFusion::clear)
      .def("yaw_rad", &HeadingFusion::yaw_rad)
      .def("bias_rad_s", &HeadingFusion::bias_rad_s)
      .def("set_bias_rad_s", &HeadingFusion::set_bias_rad_s, nb::arg("bias_rad_s"))
      .def("rate_rad_s", &HeadingFusion::rate_rad_s)
      .def("initialised", &HeadingFusion::initialised);
  def_status_and_aliases(cls);
}

void bind_dead_reckoning(nb::module_& s) {
  bind_variant<DeadReckoningVariant>(s, "DeadReckoningVariant");
  ROVER_BIND_STRUCT(s, DeadReckoningParams, ROVER_DEAD_RECKONING_PARAMS);
  nb::class_<DeadReckoning> cls(s, "DeadReckoning", "Odometry pose: exact arc, or the seed's Euler.");
  def_observer(cls);
  cls.def("reset", &DeadReckoning::reset, nb::arg("pose"))
      .def("pose", &DeadReckoning::pose)
      .def("distance_m", &DeadReckoning::distance_m);
  def_status_and_aliases(cls);
}

void bind_kalman_xy(nb::module_& s) {
  bind_variant<KalmanXyVariant>(s, "KalmanXyVariant");
  ROVER_BIND_STRUCT(s, KalmanXyParams, ROVER_KALMAN_XY_PARAMS);
  nb::class_<KalmanXy> cls(s, "KalmanXy", "Linear Kalman filter on (x, y) with GPS updates.");
  def_observer(cls);
  cls.def("reset", &KalmanXy::reset, nb::arg("pose"), nb::arg("sigma_m") = 0.0f)
      .def("pose", &KalmanXy::pose)
      .def("covariance", [](const KalmanXy& k) { return rows_of(k.covariance()); },
           "Position covariance [[xx, xy], [yx, yy]] [m^2].")
      .def("last_innovation_chi2", &KalmanXy::last_innovation_chi2);
  def_status_and_aliases(cls);
}

void bind_ekf(nb::module_& s) {
  bind_variant<EkfVariant>(s, "EkfVariant");
  ROVER_BIND_STRUCT(s, EkfParams, ROVER_EKF_PARAMS);
  nb::class_<Ekf> cls(s, "Ekf", "EKF on (x, y, phi) with input (v, gyro rate) and chi-square gating.");
  nb::enum_<Ekf::UpdateResult>(cls, "UpdateResult")
      .value("accepted", Ekf::UpdateResult::kAccepted)
      .value("rejected", Ekf::UpdateResult::kRejected)
      .value("reset", Ekf::UpdateResult::kReset)
      .value("invalid", Ekf::UpdateResult::kInvalid);
  cls.attr("ROW_X") = static_cast<int>(Ekf::kRowX);
  cls.attr("ROW_Y") = static_cast<int>(Ekf::kRowY);
  cls.attr("ROW_YAW") = static_cast<int>(Ekf::kRowYaw);
  cls.attr("ROWS_GPS") = static_cast<int>(Ekf::kRowsGps);
  cls.attr("ROWS_ALL") = static_cast<int>(Ekf::kRowsAll);
  def_observer(cls);
  cls.def(
         "update",
         [](Ekf& e, uint8_t rows, const std::array<float, 3>& y, const std::array<float, 3>& sigma) {
           return e.update(rows, y.data(), sigma.data());
         },
         nb::arg("rows"), nb::arg("y"), nb::arg("sigma"),
         "Update with the rows in `rows` (ROW_* bits); y and sigma indexed (x, y, phi).")
      .def("reset", &Ekf::reset, nb::arg("pose"), nb::arg("sigma_m") = 0.0f, nb::arg("sigma_yaw_rad") = 0.0f)
      .def("pose", &Ekf::pose)
      .def("covariance", [](const Ekf& e) { return rows_of(e.covariance()); },
           "State covariance, order (x, y, phi), as a list of rows.")
      .def("last_innovation_chi2", &Ekf::last_innovation_chi2);
  def_status_and_aliases(cls);
}

void bind_gps_locator(nb::module_& s) {
  bind_variant<GpsLocatorVariant>(s, "GpsLocatorVariant");
  ROVER_BIND_STRUCT(s, GpsLocatorParams, ROVER_GPS_LOCATOR_PARAMS);
  nb::class_<GpsLocator> cls(s, "GpsLocator", "The seed's locator: mean start position from GPS + odometry.");
  def_observer(cls);
  cls.def("reset", &GpsLocator::reset, nb::arg("pose"))
      .def("pose", &GpsLocator::pose)
      .def("start_x_m", &GpsLocator::start_x_m)
      .def("start_y_m", &GpsLocator::start_y_m)
      .def("displacement_x_m", &GpsLocator::displacement_x_m)
      .def("displacement_y_m", &GpsLocator::displacement_y_m)
      .def("samples", &GpsLocator::samples);
  def_status_and_aliases(cls);
}

}  // namespace

void register_estimation(nb::module_& m) {
  nb::module_ s = m.def_submodule("estimation", "Heading fusion and position observers (firmware/core estimation).");
  bind_common(s);
  bind_heading_fusion(s);
  bind_dead_reckoning(s);
  bind_kalman_xy(s);
  bind_ekf(s);
  bind_gps_locator(s);
}
