/**
 * @file units.h
 * @brief Unit constants shared by the protocol library and the conversions file.
 */
#pragma once

namespace iver3_interface {

constexpr double kKnotToMps = 1852.0 / 3600.0;  ///< international knot (m/s per kn)
constexpr double kFootToM = 0.3048;             ///< international foot (m per ft)
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;             ///< rad per deg
constexpr double kRadToDeg = 180.0 / kPi;             ///< deg per rad
constexpr double kRpmToRadPerSec = 2.0 * kPi / 60.0;  ///< rad/s per rpm

}  // namespace iver3_interface
