#include "tetrabot/analysis/spectrum.h"

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <numbers>

namespace tetrabot::analysis {

Spectrum AmplitudeSpectrum(const std::vector<double>& x, double dt) {
  Spectrum s;
  const size_t n = x.size();
  if (n < 4) return s;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  size_t padded = 1;
  while (padded < n) padded <<= 1;
  padded *= 8;
  std::vector<double> w(padded, 0.0);
  double window_sum = 0;
  for (size_t i = 0; i < n; ++i) {
    const double hann = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                             static_cast<double>(n - 1));
    w[i] = (x[i] - mean) * hann;
    window_sum += hann;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> out;
  fft.fwd(out, w);
  const size_t half = padded / 2;
  s.frequency_hz.resize(half);
  s.amplitude.resize(half);
  for (size_t k = 0; k < half; ++k) {
    s.frequency_hz[k] = static_cast<double>(k) / (static_cast<double>(padded) * dt);
    s.amplitude[k] = 2.0 * std::abs(out[k]) / window_sum;  // a sine of amplitude A peaks at A
  }
  return s;
}

double PeakFrequency(const Spectrum& s, double fmin, double fmax) {
  size_t best = 0;
  bool found = false;
  for (size_t k = 1; k + 1 < s.amplitude.size(); ++k) {
    if (s.frequency_hz[k] < fmin || s.frequency_hz[k] > fmax) continue;
    if (!found || s.amplitude[k] > s.amplitude[best]) {
      best = k;
      found = true;
    }
  }
  if (!found) return 0.0;
  const double a = std::log(s.amplitude[best - 1] + 1e-300);
  const double b = std::log(s.amplitude[best] + 1e-300);
  const double c = std::log(s.amplitude[best + 1] + 1e-300);
  const double denom = a - 2 * b + c;
  const double shift = denom != 0 ? 0.5 * (a - c) / denom : 0.0;
  const double df = s.frequency_hz[1] - s.frequency_hz[0];
  return s.frequency_hz[best] + shift * df;
}

}  // namespace tetrabot::analysis
