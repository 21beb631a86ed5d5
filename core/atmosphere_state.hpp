#pragma once
namespace ascentopt::core {

// Free-stream properties at one altitude. Above the atmosphere top the
// density and pressure are zero and the temperature is held at its top value
// (so a Mach number stays defined for output).
template <typename T>
struct AtmosphereState {
  T temperature;  // K
  T pressure;     // Pa
  T density;      // kg/m^3
};

}  // namespace ascentopt::core
