// gufuncs of the position-coordinates family: cylindrical and spherical
// coordinates, in radians and in degrees.  The inverse maps are templates on
// the storage type (def<template> in gufunc.hpp): their azimuth is decided on
// the value as stored.
#include "coords.hpp"
#include "gufunc.hpp"

namespace rigidkit {
namespace {

template <class S, bool Degrees>
struct CylindricalFromCartesian {
  static constexpr int nin = 1, nout = 2;
  static constexpr Core core[3] = {{3}, {3}, {0, 0, true}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return cylindrical_from_cartesian<S, Degrees>(in[0], out[0], out[1][0]);
  }
};

template <class S, bool Degrees>
struct SphericalFromCartesian {
  static constexpr int nin = 1, nout = 2;
  static constexpr Core core[3] = {{3}, {3}, {0, 0, true}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return spherical_from_cartesian<S, Degrees>(in[0], out[0], out[1][0]);
  }
};

template <bool Degrees>
struct CartesianFromCylindrical {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return cartesian_from_cylindrical<Degrees>(in[0], out[0]);
  }
};

template <bool Degrees>
struct CartesianFromSpherical {
  static constexpr int nin = 1, nout = 1;
  static constexpr Core core[2] = {{3}, {3}};
  template <class T>
  static bool run(const T* const* in, T* const* out) noexcept {
    return cartesian_from_spherical<Degrees>(in[0], out[0]);
  }
};

template <class S> using CylRad = CylindricalFromCartesian<S, false>;
template <class S> using CylDeg = CylindricalFromCartesian<S, true>;
template <class S> using SphRad = SphericalFromCartesian<S, false>;
template <class S> using SphDeg = SphericalFromCartesian<S, true>;

const GufuncDef rows[] = {
    def<CylRad>("cylindrical_from_cartesian", "(3)->(3),()",
                "(r, theta, h) of (x, y, z), theta = atan2(y, x) in (-pi, pi]; and the status."),
    def<CylDeg>("cylindrical_from_cartesian_deg", "(3)->(3),()",
                "(r, theta, h) of (x, y, z), theta in degrees in (-180, 180]; and the status."),
    def<CartesianFromCylindrical<false>>("cartesian_from_cylindrical", "(3)->(3)",
                                         "(r cos theta, r sin theta, h), r >= 0, theta in radians."),
    def<CartesianFromCylindrical<true>>("cartesian_from_cylindrical_deg", "(3)->(3)",
                                        "(r cos theta, r sin theta, h), r >= 0, theta in degrees (exact at 90k)."),
    def<SphRad>("spherical_from_cartesian", "(3)->(3),()",
                "(r, theta, phi) of (x, y, z): polar theta in [0, pi], azimuth phi in (-pi, pi]; and the status."),
    def<SphDeg>("spherical_from_cartesian_deg", "(3)->(3),()",
                "(r, theta, phi) of (x, y, z), angles in degrees; and the status."),
    def<CartesianFromSpherical<false>>("cartesian_from_spherical", "(3)->(3)",
                                       "(r sin theta cos phi, r sin theta sin phi, r cos theta), r >= 0, radians."),
    def<CartesianFromSpherical<true>>("cartesian_from_spherical_deg", "(3)->(3)",
                                      "The same with angles in degrees (exact at multiples of 90)."),
};

}  // namespace

extern const GufuncTable coords_table{rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace rigidkit
