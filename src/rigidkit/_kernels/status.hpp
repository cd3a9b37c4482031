// The per-element status codes of the inverse problems; kernels write them as
// reals into an int8 status output (Core::status).  This is their one
// definition: the extension module exports kStatusNames as STATUS_CODES, from
// which rigidkit.Status (src/rigidkit/_status.py) and the _xp backend take
// their names and values.
#pragma once

namespace rigidkit {

enum class Status : int {
  regular = 0,
  axis_undefined = 1,
  half_turn = 2,
  gimbal_lock = 3,
  azimuth_undefined = 4,
  origin = 5,
};

/// A status as the real a kernel writes into its status output.
template <class T>
constexpr T status_code(Status s) noexcept {
  return T(static_cast<int>(s));
}

/// Every status with its Python name (rigidkit.Status member), in code order.
struct StatusName {
  const char* name;
  Status code;
};
inline constexpr StatusName kStatusNames[] = {
    {"REGULAR", Status::regular},
    {"AXIS_UNDEFINED", Status::axis_undefined},
    {"HALF_TURN", Status::half_turn},
    {"GIMBAL_LOCK", Status::gimbal_lock},
    {"AZIMUTH_UNDEFINED", Status::azimuth_undefined},
    {"ORIGIN", Status::origin},
};

}  // namespace rigidkit
