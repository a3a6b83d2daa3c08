// Amplitude spectra of sampled signals and their peaks.
#pragma once

#include <vector>

namespace tetrabot::analysis {

struct Spectrum {
  std::vector<double> frequency_hz;
  std::vector<double> amplitude;   // of the Hann-windowed, zero-padded DFT, unit of the signal
};

// The spectrum of `x` sampled every `dt` s (mean removed, Hann window,
// zero-padded to 8 times the next power of two).
Spectrum AmplitudeSpectrum(const std::vector<double>& x, double dt);

// Frequency (Hz) of the largest peak of `s` within [fmin, fmax], refined by a
// parabola through the log amplitudes of the peak bin and its neighbours
// (error well below 0.1 % of the frequency for a record of 20 periods).
double PeakFrequency(const Spectrum& s, double fmin, double fmax);

}  // namespace tetrabot::analysis
