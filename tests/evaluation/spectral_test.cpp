#include "reachcast/evaluation/spectral.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using Complex = std::complex<double>;

// Direct O(n²) DFT with the angle reduced modulo n (exact twiddles).
std::vector<Complex> direct_dft(const std::vector<Complex>& x, size_t nfft) {
  std::vector<Complex> out(nfft);
  for (size_t k = 0; k < nfft; ++k) {
    Complex sum = 0;
    for (size_t j = 0; j < x.size(); ++j) {
      sum +=
          x[j] * std::polar(1.0, -2.0 * std::numbers::pi * double((j * k) % nfft) / double(nfft));
    }
    out[k] = sum;
  }
  return out;
}

// The 2012 SAL written out plainly: full 1000-point DFT, DC normalisation, bins 0..199.
double plain_sal(const std::vector<double>& v) {
  std::vector<Complex> x(v.begin(), v.end());
  const auto spectrum = direct_dft(x, 1000);
  const int kc = 200;  // 20 Hz · 1000 samples · 0.01 s
  double arc = 0;
  for (int k = 1; k < kc; ++k) {
    const double dv = (std::abs(spectrum[k]) - std::abs(spectrum[k - 1])) / std::abs(spectrum[0]);
    arc += std::sqrt(1.0 / ((kc - 1.0) * (kc - 1.0)) + dv * dv);
  }
  return -arc;
}

// Minimum-jerk speed profile over `duration` s at 0.01 s: v ∝ 30 τ²(1 − τ)².
std::vector<double> minimum_jerk_speed(double duration) {
  const int n = int(std::lround(duration / 0.01)) + 1;
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) {
    const double tau = double(k) / double(n - 1);
    v[k] = 30 * tau * tau * (1 - tau) * (1 - tau) / duration;
  }
  return v;
}

TEST(Fft, MatchesDirectDft) {
  RandomStream rng(3);
  for (const size_t n : {1u, 2u, 4u, 8u, 64u, 1024u, 4096u}) {
    std::vector<Complex> x(n);
    for (auto& c : x) c = {rng.normal(), rng.normal()};
    const auto expected = direct_dft(x, n);
    fft_radix2(x);
    double worst = 0;
    for (size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(x[k] - expected[k]));
    EXPECT_LT(worst, 1e-9) << "n = " << n;
  }
}

TEST(Fft, RejectsSizesThatAreNotPowersOfTwo) {
  std::vector<Complex> x(1000);
  EXPECT_THROW(fft_radix2(x), InputError);
  x.clear();
  EXPECT_THROW(fft_radix2(x), InputError);
}

TEST(DftMagnitudes, AgreeWithZeroPaddedFft) {
  RandomStream rng(4);
  std::vector<double> signal(200);
  for (auto& s : signal) s = rng.uniform();
  std::vector<Complex> padded(1024);
  std::copy(signal.begin(), signal.end(), padded.begin());
  fft_radix2(padded);
  const auto magnitudes = dft_magnitudes(signal, 1024, 300);
  ASSERT_EQ(magnitudes.size(), 300u);
  for (size_t k = 0; k < magnitudes.size(); ++k)
    EXPECT_NEAR(magnitudes[k], std::abs(padded[k]), 1e-10);
  EXPECT_THROW(dft_magnitudes(signal, 100, 10), InputError);
  EXPECT_THROW(dft_magnitudes(signal, 1000, 0), InputError);
}

TEST(SpectralArcLength, AgreesWithPlainImplementation) {
  RandomStream rng(5);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> v = minimum_jerk_speed(0.8 + 0.5 * trial);
    for (auto& x : v) x += 0.05 * rng.uniform();
    EXPECT_NEAR(spectral_arc_length(v, 0.01), plain_sal(v), 1e-10);
  }
}

TEST(SpectralArcLength, ImpulseHasFlatSpectrumAndArcLengthMinusOne) {
  // |V_k| is the same for every k, so the arc is the straight segment of length 1.
  EXPECT_NEAR(spectral_arc_length({0, 0, 4, 0, 0}, 0.01), -1.0, testing::kRoundoff);
}

TEST(SpectralArcLength, IsInvariantToAmplitude) {
  const std::vector<double> v = minimum_jerk_speed(1.2);
  std::vector<double> scaled = v;
  for (auto& x : scaled) x *= 37.5;
  EXPECT_NEAR(spectral_arc_length(scaled, 0.01), spectral_arc_length(v, 0.01), testing::kRoundoff);
}

TEST(SpectralArcLength, SubmovementsAndNoiseAreLessSmooth) {
  const std::vector<double> bell = minimum_jerk_speed(1.0);
  // Two overlapping submovements of the same total duration.
  std::vector<double> two(bell.size(), 0.0);
  const auto half = minimum_jerk_speed(0.6);
  for (size_t k = 0; k < half.size(); ++k) {
    two[k] += half[k];
    two[k + bell.size() - half.size()] += half[k];
  }
  // Noise of 0.1 makes a single realisation less smooth only ~85 % of the time (the SAL changes by
  // ~1 %), so the property is checked on the mean of 10 realisations.
  RandomStream rng(6);
  std::vector<double> tremor = bell;
  double noisy_mean = 0.0;
  for (int r = 0; r < 10; ++r) {
    std::vector<double> noisy = bell;
    for (auto& x : noisy) x += 0.1 * rng.normal();
    noisy_mean += spectral_arc_length(noisy, 0.01) / 10.0;
  }
  for (size_t k = 0; k < tremor.size(); ++k)
    tremor[k] += 0.3 * std::sin(0.08 * std::numbers::pi * double(k));  // 4 Hz
  const double smooth = spectral_arc_length(bell, 0.01);
  EXPECT_LT(smooth, -1.0);
  EXPECT_LT(spectral_arc_length(two, 0.01), smooth);
  EXPECT_LT(noisy_mean, smooth);
  EXPECT_LT(spectral_arc_length(tremor, 0.01), smooth);
  // SPARC's amplitude threshold ignores broadband noise below 5 % of the peak (by design), but not
  // submovements or a tremor.
  EXPECT_LT(sparc(two, 0.01), sparc(bell, 0.01));
  EXPECT_LT(sparc(tremor, 0.01), sparc(bell, 0.01));
}

TEST(SpectralArcLength, RejectsInvalidInput) {
  EXPECT_THROW(spectral_arc_length({}, 0.01), InputError);
  EXPECT_THROW(spectral_arc_length({1, std::nan(""), 1}, 0.01), InputError);
  EXPECT_THROW(spectral_arc_length({0, 0, 0}, 0.01), InputError);
  EXPECT_THROW(spectral_arc_length({1, 2, 1}, 0.0), InputError);
  EXPECT_THROW(spectral_arc_length({1, 2, 1}, 0.01, {.padded_length = 1000, .cutoff = 60}),
               InputError);
}

TEST(Sparc, ReferenceValueOfGaussianProfile) {
  // Balasubramanian et al.'s reference implementation: exp(−5t²), t ∈ [−1, 1) at 100 Hz.
  std::vector<double> v;
  for (int k = -100; k < 100; ++k) v.push_back(std::exp(-5.0 * (k * 0.01) * (k * 0.01)));
  EXPECT_NEAR(sparc(v, 0.01), -1.41403, 1e-4);
}

TEST(Sparc, ImpulseAndScale) {
  EXPECT_NEAR(sparc({0, 0, 1, 0}, 0.01), -1.0, testing::kRoundoff);
  const std::vector<double> v = minimum_jerk_speed(0.9);
  std::vector<double> scaled = v;
  for (auto& x : scaled) x *= 0.02;
  EXPECT_NEAR(sparc(scaled, 0.01), sparc(v, 0.01), testing::kRoundoff);
  EXPECT_THROW(sparc({0, 0}, 0.01), InputError);
  EXPECT_THROW(sparc({}, 0.01), InputError);
}

MotionSamples moving_samples(const std::vector<double>& time, double rate_x, double omega_z) {
  MotionSamples s;
  const Index n = Index(time.size());
  s.points.resize(15, n);
  s.palm_pose.resize(7, n);
  for (Index i = 0; i < n; ++i) {
    const double t = time[size_t(i)];
    for (int k = 0; k < 5; ++k) s.points.block<3, 1>(3 * k, i) << rate_x * t, double(k), 0;
    s.palm_pose.col(i) << rate_x * t, 4, 0, std::cos(omega_z * t / 2), 0, 0,
        std::sin(omega_z * t / 2);
  }
  s.time = time;
  return s;
}

TEST(SpeedProfile, UsesTrueTimeStepsAndTheDtwMetrics) {
  const std::vector<double> time = {0, 0.002, 0.012, 0.03, 0.035};
  const MotionSamples s = moving_samples(time, 0.8, 2.0);
  const auto joints = speed_profile(s, MotionMetric::joint_centres);
  const auto task = speed_profile(s, MotionMetric::task_space);
  ASSERT_EQ(joints.size(), time.size());
  ASSERT_EQ(task.size(), time.size());
  for (size_t k = 0; k < time.size(); ++k) {
    EXPECT_NEAR(joints[k], 5 * 0.8, 1e-9);         // 5 points at 0.8 m/s
    EXPECT_NEAR(task[k], 0.8 + 0.05 * 2.0, 1e-9);  // palm speed + 0.05 × angular speed
  }
  EXPECT_THROW(speed_profile(moving_samples({0}, 1, 1), MotionMetric::task_space), InputError);
}

TEST(ResampleUniform, InterpolatesLinearlyAndKeepsUniformInput) {
  const std::vector<double> time = {0, 0.002, 0.012, 0.03, 0.035, 0.041};
  std::vector<double> values;
  for (const double t : time) values.push_back(3 - 20 * t);
  const auto out = resample_uniform(time, values, 0.01);
  ASSERT_EQ(out.size(), 5u);  // 0, 0.01, ..., 0.04
  for (size_t k = 0; k < out.size(); ++k)
    EXPECT_NEAR(out[k], 3 - 20 * 0.01 * double(k), testing::kRoundoff);

  std::vector<double> uniform_time, uniform_values;
  for (int k = 0; k <= 150; ++k) {
    uniform_time.push_back(double(k) * 0.01);
    uniform_values.push_back(std::sin(0.1 * k));
  }
  EXPECT_EQ(resample_uniform(uniform_time, uniform_values, 0.01), uniform_values);
  EXPECT_THROW(resample_uniform({0, 1}, {1}, 0.01), InputError);
  EXPECT_THROW(resample_uniform({0, 0}, {1, 1}, 0.01), InputError);
  EXPECT_THROW(resample_uniform({0, 1}, {1, 1}, 0), InputError);
}

}  // namespace
}  // namespace reachcast
