#pragma once
// The per-particle attributes ksph knows. A run allocates only the ones it asks for.
#include <array>
#include <bitset>
#include <string_view>

namespace ksph {

enum class Scalar : int {
  Mass,
  Density,
  SmoothingLength,
  InternalEnergy,  // u, specific internal energy (density-energy formulation)
  Entropy,         // A in P = A rho^gamma (density-entropy formulation)
  Pressure,
  SoundSpeed,
  Omega,           // grad-h correction factor
  ThermalRate,     // du/dt or dA/dt
  ViscosityAlpha,  // per-particle alpha of a time-dependent switch
  AlphaRate,       // d alpha / dt
  DivV,            // velocity divergence
  CurlV,           // |curl v| (Balsara switch)
  SignalSpeed,     // max signal velocity over neighbours (time step)
  NeighborCount,
  TimeBin,         // individual steps: the particle's bin in the current block (step = block / 2^bin)
  TimeStep,        // individual steps: the length of the particle's last completed step
  DiffusionAlpha,  // per-particle conductivity coefficient of a conductivity switch
  Count
};

enum class Vector : int { Position, Velocity, Acceleration, Count };

inline constexpr int kScalarCount = static_cast<int>(Scalar::Count);
inline constexpr int kVectorCount = static_cast<int>(Vector::Count);

// Names as they appear in snapshots (SWIFT/GADGET conventions where one exists).
inline constexpr std::array<std::string_view, kScalarCount> kScalarNames = {
    "Masses",       "Density",     "SmoothingLength", "InternalEnergy", "Entropy",   "Pressure",
    "SoundSpeed",   "Omega",       "ThermalRate",     "ViscosityAlpha", "AlphaRate", "VelocityDivergence",
    "VelocityCurl", "SignalSpeed", "NeighborCount",   "TimeBin",        "TimeStep",  "DiffusionAlpha"};
inline constexpr std::array<std::string_view, kVectorCount> kVectorNames = {"Coordinates", "Velocities",
                                                                            "Accelerations"};

// Which attributes a ParticleSet allocates. Position, velocity, mass and id always are.
class FieldSet {
 public:
  FieldSet() {
    add(Vector::Position);
    add(Vector::Velocity);
    add(Scalar::Mass);
  }
  FieldSet& add(Scalar f) {
    scalars_.set(static_cast<int>(f));
    return *this;
  }
  FieldSet& add(Vector f) {
    vectors_.set(static_cast<int>(f));
    return *this;
  }
  bool has(Scalar f) const { return scalars_.test(static_cast<int>(f)); }
  bool has(Vector f) const { return vectors_.test(static_cast<int>(f)); }
  int scalar_count() const { return static_cast<int>(scalars_.count()); }
  int vector_count() const { return static_cast<int>(vectors_.count()); }
  bool operator==(const FieldSet& o) const { return scalars_ == o.scalars_ && vectors_ == o.vectors_; }

 private:
  std::bitset<kScalarCount> scalars_;
  std::bitset<kVectorCount> vectors_;
};

}  // namespace ksph
