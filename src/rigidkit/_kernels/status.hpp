// The per-element status codes, as rigidkit.Status (src/rigidkit/_status.py)
// defines them; kernels write them as reals into an int8 status output
// (Core::status).  The two lists must stay the same: tests compare the
// statuses the kernels report with rigidkit.Status members.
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

}  // namespace rigidkit
