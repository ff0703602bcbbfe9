#pragma once
// SinusoidTarget: an analytic CMC target
//     q(t) = offset + amplitude sin(2 pi f t + phase)
// with exact derivatives of every order, e.g. the knee-flexion task's
// 25 + 20 sin(2 pi 0.5 t - pi/2) deg (5 deg at t = 0, 45 deg at t = 1 s).
// Values in radians (or metres); convert degrees where they enter.
#include <SimTKcommon.h>

#include <memory>

namespace kneesim {

class SinusoidTarget : public SimTK::Function {
public:
    SinusoidTarget(double offset, double amplitude, double frequency_Hz, double phase_rad);

    SimTK::Real calcValue(const SimTK::Vector& t) const override;
    SimTK::Real calcDerivative(const SimTK::Array_<int>& derivComponents, const SimTK::Vector& t) const override;
    int getArgumentSize() const override { return 1; }
    int getMaxDerivativeOrder() const override { return 100; }
    SimTK::Function* clone() const override { return new SinusoidTarget(*this); }

private:
    double offset_, amplitude_, omega_rad_per_s_, phase_rad_;
};

inline std::shared_ptr<const SimTK::Function> makeSinusoidTarget(double offset, double amplitude, double frequency_Hz,
                                                                 double phase_rad) {
    return std::make_shared<SinusoidTarget>(offset, amplitude, frequency_Hz, phase_rad);
}

}  // namespace kneesim
