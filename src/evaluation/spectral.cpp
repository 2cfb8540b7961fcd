#include "reachcast/evaluation/spectral.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reachcast/core/error.hpp"

namespace reachcast {

namespace {

void check_profile(const std::vector<double>& speed, double dt, const char* who) {
  check_input(!speed.empty(), who, ": empty speed profile, expected at least 1 sample");
  check_input(dt > 0 && std::isfinite(dt), who, ": dt = ", dt, ", expected a positive time step");
  for (size_t k = 0; k < speed.size(); ++k) {
    check_input(std::isfinite(speed[k]), who, ": speed[", k, "] = ", speed[k],
                ", expected a finite value");
  }
}

}  // namespace

std::vector<double> speed_profile(const MotionSamples& motion, MotionMetric metric) {
  const Index n =
      metric == MotionMetric::joint_centres ? motion.points.cols() : motion.palm_pose.cols();
  check_input(n >= 2, "speed_profile: ", n, " frames, expected at least 2");
  check_input(Index(motion.time.size()) == n, "speed_profile: ", motion.time.size(), " times for ",
              n, " frames, expected one time per frame");
  if (metric == MotionMetric::joint_centres) {
    check_input(motion.points.rows() == 3 * kNumEvaluatedPoints,
                "speed_profile: ", motion.points.rows(), " point rows, expected ",
                3 * kNumEvaluatedPoints);
  } else {
    check_input(motion.palm_pose.rows() == 7, "speed_profile: ", motion.palm_pose.rows(),
                " palm pose rows, expected 7 (x y z qw qx qy qz)");
  }
  std::vector<double> speed(static_cast<size_t>(n));
  for (Index t = 0; t + 1 < n; ++t) {
    const double step = motion.time[size_t(t) + 1] - motion.time[size_t(t)];
    check_input(step > 0, "speed_profile: time step ", step, " at frame ", t + 1,
                ", expected strictly increasing times");
    speed[size_t(t)] = frame_distance(metric, motion, t + 1, motion, t) / step;
  }
  speed[size_t(n) - 1] = speed[size_t(n) - 2];
  return speed;
}

std::vector<double> resample_uniform(const std::vector<double>& time,
                                     const std::vector<double>& values,
                                     double dt) {
  check_input(!time.empty(), "resample_uniform: no sample, expected at least 1");
  check_input(time.size() == values.size(), "resample_uniform: ", time.size(), " times for ",
              values.size(), " values, expected as many");
  check_input(dt > 0 && std::isfinite(dt), "resample_uniform: dt = ", dt,
              ", expected a positive time step");
  for (size_t k = 1; k < time.size(); ++k) {
    check_input(time[k] > time[k - 1], "resample_uniform: time[", k, "] = ", time[k], " after ",
                time[k - 1], ", expected strictly increasing times");
  }
  const double start = time.front();
  // The tolerance keeps the last sample when the span is a whole number of steps up to rounding.
  const auto count = size_t(std::floor((time.back() - start) / dt + 1e-9)) + 1;
  std::vector<double> out(count);
  size_t segment = 0;
  for (size_t k = 0; k < count; ++k) {
    const double t = start + double(k) * dt;
    while (segment + 2 < time.size() && time[segment + 1] <= t) ++segment;
    if (time.size() == 1 || t >= time.back()) {
      out[k] = values.back();
      continue;
    }
    const double w = (t - time[segment]) / (time[segment + 1] - time[segment]);
    out[k] = w <= 0 ? values[segment] : (1 - w) * values[segment] + w * values[segment + 1];
  }
  return out;
}

std::vector<double> uniform_speed_profile(const MotionSamples& motion,
                                          MotionMetric metric,
                                          double dt) {
  return resample_uniform(motion.time, speed_profile(motion, metric), dt);
}

std::vector<double> dft_magnitudes(const std::vector<double>& signal, int nfft, int num_bins) {
  check_input(nfft >= 1 && size_t(nfft) >= signal.size(), "dft_magnitudes: nfft = ", nfft, " for ",
              signal.size(), " samples, expected nfft ≥ the signal length");
  check_input(num_bins >= 1 && num_bins <= nfft, "dft_magnitudes: ", num_bins,
              " bins, expected 1 to nfft = ", nfft);
  // Twiddles from exact angles, indexed by (j·k) mod nfft.
  std::vector<double> c(static_cast<size_t>(nfft)), s(static_cast<size_t>(nfft));
  for (int r = 0; r < nfft; ++r) {
    const double angle = 2.0 * std::numbers::pi * double(r) / double(nfft);
    c[size_t(r)] = std::cos(angle);
    s[size_t(r)] = std::sin(angle);
  }
  std::vector<double> magnitudes(static_cast<size_t>(num_bins));
  for (int k = 0; k < num_bins; ++k) {
    double re = 0, im = 0;
    size_t index = 0;
    for (const double x : signal) {
      re += x * c[index];
      im -= x * s[index];
      index += size_t(k);
      if (index >= size_t(nfft)) index -= size_t(nfft);
    }
    magnitudes[size_t(k)] = std::hypot(re, im);
  }
  return magnitudes;
}

double spectral_arc_length(const std::vector<double>& speed, double dt, const SalOptions& options) {
  check_profile(speed, dt, "spectral_arc_length");
  check_input(options.padded_length >= 1,
              "spectral_arc_length: padded_length = ", options.padded_length,
              ", expected at least 1");
  check_input(options.cutoff > 0 && options.cutoff <= 0.5 / dt,
              "spectral_arc_length: cutoff = ", options.cutoff, " Hz, expected in (0, ", 0.5 / dt,
              "] (the Nyquist frequency)");
  const int nfft = std::max(options.padded_length, int(speed.size()));
  const int bins = int(std::lround(options.cutoff * double(nfft) * dt));
  check_input(bins >= 2, "spectral_arc_length: ", bins,
              " bins below the cut-off, expected at least 2 (raise cutoff or padded_length)");
  const std::vector<double> magnitude = dft_magnitudes(speed, nfft, bins);
  check_input(magnitude[0] > 0,
              "spectral_arc_length: the speed profile sums to 0 (no motion); "
              "SAL is undefined");
  const double inv_dc = 1.0 / magnitude[0];
  const double df = 1.0 / double(bins - 1);
  double arc = 0.0;
  for (int k = 1; k < bins; ++k) {
    const double dv = (magnitude[size_t(k)] - magnitude[size_t(k) - 1]) * inv_dc;
    arc += std::sqrt(df * df + dv * dv);
  }
  return -arc;
}

void fft_radix2(std::vector<std::complex<double>>& data) {
  const size_t n = data.size();
  check_input(n >= 1 && (n & (n - 1)) == 0, "fft_radix2: ", n, " samples, expected a power of two");
  // Bit-reversal permutation.
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(data[i], data[j]);
  }
  std::vector<std::complex<double>> twiddle(n / 2);
  for (size_t k = 0; k < n / 2; ++k) {
    twiddle[k] = std::polar(1.0, -2.0 * std::numbers::pi * double(k) / double(n));
  }
  for (size_t length = 2; length <= n; length <<= 1) {
    const size_t half = length / 2, stride = n / length;
    for (size_t start = 0; start < n; start += length) {
      for (size_t k = 0; k < half; ++k) {
        const std::complex<double> odd = twiddle[k * stride] * data[start + k + half];
        data[start + k + half] = data[start + k] - odd;
        data[start + k] += odd;
      }
    }
  }
}

double sparc(const std::vector<double>& speed, double dt, const SparcOptions& options) {
  check_profile(speed, dt, "sparc");
  check_input(options.pad_level >= 0 && options.pad_level <= 16,
              "sparc: pad_level = ", options.pad_level, ", expected 0 to 16");
  check_input(options.cutoff > 0, "sparc: cutoff = ", options.cutoff, " Hz, expected > 0");
  check_input(options.amplitude_threshold >= 0 && options.amplitude_threshold < 1,
              "sparc: amplitude_threshold = ", options.amplitude_threshold, ", expected in [0, 1)");
  int exponent = 0;  // ceil(log2 n) without floating point
  while ((size_t(1) << exponent) < speed.size()) ++exponent;
  const size_t nfft = size_t(1) << (exponent + options.pad_level);
  std::vector<std::complex<double>> spectrum(nfft);
  std::copy(speed.begin(), speed.end(), spectrum.begin());
  fft_radix2(spectrum);
  std::vector<double> magnitude(nfft);
  double peak = 0;
  for (size_t k = 0; k < nfft; ++k) peak = std::max(peak, magnitude[k] = std::abs(spectrum[k]));
  check_input(peak > 0, "sparc: the speed profile is zero everywhere; SPARC is undefined");
  const double bin_width = 1.0 / (double(nfft) * dt);
  // Bins up to the cut-off, then the adaptive range between the first and the last bin above
  // the amplitude threshold.
  size_t first = nfft, last = 0;
  for (size_t k = 0; k < nfft && double(k) * bin_width <= options.cutoff; ++k) {
    magnitude[k] /= peak;
    if (magnitude[k] >= options.amplitude_threshold) {
      first = std::min(first, k);
      last = k;
    }
  }
  check_input(first < nfft, "sparc: no bin up to ", options.cutoff,
              " Hz reaches the amplitude threshold ", options.amplitude_threshold);
  if (last == first) return 0.0;
  const double span = double(last - first) * bin_width;
  const double df = bin_width / span;
  double arc = 0.0;
  for (size_t k = first + 1; k <= last; ++k) {
    const double dv = magnitude[k] - magnitude[k - 1];
    arc += std::sqrt(df * df + dv * dv);
  }
  return -arc;
}

}  // namespace reachcast
