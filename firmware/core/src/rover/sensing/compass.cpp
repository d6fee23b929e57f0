// SPDX-License-Identifier: MIT
#include "rover/sensing/compass.h"

#include <math.h>

#include "rover/math/angle.h"

namespace rover {
namespace sensing {

namespace {

float pick(MagAxis axis, float x, float y, float z) {
  switch (axis) {
    case MagAxis::kMinusX:
      return -x;
    case MagAxis::kPlusY:
      return y;
    case MagAxis::kMinusY:
      return -y;
    case MagAxis::kPlusZ:
      return z;
    case MagAxis::kMinusZ:
      return -z;
    case MagAxis::kPlusX:
    default:
      return x;
  }
}

// [0, 2 pi): the compass convention reports 0..360 deg.
float wrap_two_pi(float a_rad) {
  float w = math::wrap_angle_rad(a_rad);
  if (w < 0.0f) w += math::kTwoPi;
  if (w >= math::kTwoPi) w -= math::kTwoPi;
  return w;
}

}  // namespace

float compass_heading_to_yaw_rad(float heading_rad, float declination_rad) {
  return math::wrap_angle_rad(0.5f * math::kPi - heading_rad - declination_rad);
}

float yaw_to_compass_heading_rad(float yaw_rad, float declination_rad) {
  return wrap_two_pi(0.5f * math::kPi - yaw_rad - declination_rad);
}

void compass_robot_axes(const CompassParams& params, int16_t raw_x, int16_t raw_y, int16_t raw_z,
                        float* forward_lsb, float* left_lsb, float* up_lsb) {
  const float x = static_cast<float>(raw_x);
  const float y = static_cast<float>(raw_y);
  const float z = static_cast<float>(raw_z);
  *forward_lsb = pick(params.forward_axis, x, y, z);
  *left_lsb = pick(params.left_axis, x, y, z);
  *up_lsb = pick(params.up_axis, x, y, z);
}

Compass::Compass(const CompassParams& params) : _params(params) {}

const CompassReading& Compass::update(int16_t raw_x, int16_t raw_y, int16_t raw_z) {
  const CompassParams& p = _params;
  if (raw_x == p.overflow_raw || raw_y == p.overflow_raw || raw_z == p.overflow_raw) {
    _reading.valid = false;
    return _reading;
  }
  float f = 0.0f, l = 0.0f, u = 0.0f;
  compass_robot_axes(p, raw_x, raw_y, raw_z, &f, &l, &u);
  f -= p.hard_iron_forward_lsb;
  l -= p.hard_iron_left_lsb;
  u -= p.hard_iron_up_lsb;
  const float gain = p.lsb_per_ut > 0.0f ? 1.0f / p.lsb_per_ut : 0.0f;
  _reading.forward_ut = (p.soft_iron_ff * f + p.soft_iron_fl * l) * gain;
  _reading.left_ut = (p.soft_iron_lf * f + p.soft_iron_ll * l) * gain;
  _reading.up_ut = u * gain;
  _reading.horizontal_ut = sqrtf(_reading.forward_ut * _reading.forward_ut + _reading.left_ut * _reading.left_ut);
  if (!(_reading.horizontal_ut > 0.0f)) {
    _reading.valid = false;
    _reading.disturbed = true;
    return _reading;
  }
  _reading.valid = true;
  // For a level robot, north lies atan2(left, forward) CCW of forward, which is the clockwise
  // angle from north to forward: the heading.
  _reading.heading_rad = wrap_two_pi(atan2f(_reading.left_ut, _reading.forward_ut));
  _reading.yaw_rad = compass_heading_to_yaw_rad(_reading.heading_rad, p.declination_rad);
  if (p.expected_field_ut > 0.0f) {
    const float dev = fabsf(_reading.horizontal_ut - p.expected_field_ut);
    _reading.disturbed = dev > p.field_tolerance * p.expected_field_ut;
  } else {
    _reading.disturbed = false;
  }
  return _reading;
}

CompassCalibrator::CompassCalibrator(const CompassParams& params) : _params(params) {}

void CompassCalibrator::add(int16_t raw_x, int16_t raw_y, int16_t raw_z) {
  const int16_t ovf = _params.overflow_raw;
  if (raw_x == ovf || raw_y == ovf || raw_z == ovf) return;
  float f = 0.0f, l = 0.0f, u = 0.0f;
  compass_robot_axes(_params, raw_x, raw_y, raw_z, &f, &l, &u);
  if (_count == 0) {
    _min_f = _max_f = f;
    _min_l = _max_l = l;
  } else {
    if (f < _min_f) _min_f = f;
    if (f > _max_f) _max_f = f;
    if (l < _min_l) _min_l = l;
    if (l > _max_l) _max_l = l;
  }
  if (_count != UINT16_MAX) ++_count;
}

bool CompassCalibrator::ready() const { return _count >= 2 && _max_f > _min_f && _max_l > _min_l; }

bool CompassCalibrator::apply(CompassParams* params) const {
  if (!ready()) return false;
  const float rf = 0.5f * (_max_f - _min_f);
  const float rl = 0.5f * (_max_l - _min_l);
  const float r = 0.5f * (rf + rl);
  params->hard_iron_forward_lsb = 0.5f * (_max_f + _min_f);
  params->hard_iron_left_lsb = 0.5f * (_max_l + _min_l);
  params->soft_iron_ff = r / rf;
  params->soft_iron_fl = 0.0f;
  params->soft_iron_lf = 0.0f;
  params->soft_iron_ll = r / rl;
  if (params->lsb_per_ut > 0.0f) params->expected_field_ut = r / params->lsb_per_ut;
  return true;
}

}  // namespace sensing
}  // namespace rover
