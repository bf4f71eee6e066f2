#ifndef XHMAP_GEOMETRY_ANGLES_H_
#define XHMAP_GEOMETRY_ANGLES_H_

namespace xhmap::geometry {

// The one pi of the project (std::numbers::pi is C++20, M_PI is POSIX).
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;

// Degrees of an angle in radians, for people (logs, diagnostics).
constexpr double DegreesFromRadians(double angle_rad) { return angle_rad * 180.0 / kPi; }

}  // namespace xhmap::geometry

#endif  // XHMAP_GEOMETRY_ANGLES_H_
