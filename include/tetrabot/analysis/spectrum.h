// Amplitude spectra of sampled signals and their peaks.
#pragma once

#include <vector>

namespace tetrabot::analysis {

struct Spectrum {
  std::vector<double> frequency_hz;  // Hz, bin k at k / (padded length * dt), from 0
  std::vector<double> amplitude;     // of the Hann-windowed, zero-padded DFT, unit of the signal
};

// The spectrum of `x` sampled every `dt` s (dt > 0; mean removed, Hann
// window, zero-padded to 8 times the next power of two); a sine of amplitude
// A peaks at about A. Empty for fewer than 4 samples. Throws nothing.
Spectrum AmplitudeSpectrum(const std::vector<double>& x, double dt);

// Frequency (Hz) of the largest peak of `s` within [fmin, fmax], refined by a
// parabola through the log amplitudes of the peak bin and its neighbours
// (error well below 0.1 % of the frequency for a record of 20 periods); 0
// when no inner bin lies in the band. Throws nothing.
double PeakFrequency(const Spectrum& s, double fmin, double fmax);

}  // namespace tetrabot::analysis
