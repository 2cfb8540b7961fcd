#pragma once
/// Smoothness by the spectral arc length of a speed profile: the 2012 measure the paper uses (SAL,
/// Balasubramanian et al. 2012) and the 2015 thresholded SPARC (Balasubramanian et al. 2015).

#include <complex>
#include <vector>

#include "reachcast/evaluation/motion_samples.hpp"

namespace reachcast {

/// Time step of the speed profiles given to the spectral measures (s). Predictions are already at
/// this step; recordings are resampled to it (see uniform_speed_profile).
inline constexpr double kSpectralTimeStep = 0.01;

/// Speed of a motion under a metric, on its own frames:
///   v_t = dist(P_{t+1}, P_t) / (time_{t+1} − time_t),  t = 0..T−2,   v_{T−1} = v_{T−2},
/// with dist the metric of the DTW cost (as in the original): for joint_centres the sum of the
/// 5 point distances, for task_space ‖Δp_palm‖ + 0.1·acos(|⟨q_t, q_{t+1}⟩|), i.e. palm speed plus
/// 0.05 × angular speed. The true time steps are used (the original divided by √dt, harmless for
/// uniform steps because of the DC normalisation, but wrong for the recordings' varying steps).
/// v_t is attached to time_t.
/// @throws InputError for fewer than 2 frames or a time count different from the frame count.
std::vector<double> speed_profile(const MotionSamples& motion, MotionMetric metric);

/// Linear interpolation of (time, values) at time[0] + k·dt, k = 0..K with
/// K = floor((time.back() − time[0]) / dt + 1e-9): values at a uniform step for the FFT. When
/// `time` is already k·dt the values are returned unchanged.
/// @throws InputError for empty or mismatched inputs, dt ≤ 0 or times not strictly increasing.
std::vector<double> resample_uniform(const std::vector<double>& time,
                                     const std::vector<double>& values,
                                     double dt);

/// speed_profile resampled to a uniform `dt` (default 0.01 s), the input of the spectral measures.
std::vector<double> uniform_speed_profile(const MotionSamples& motion,
                                          MotionMetric metric,
                                          double dt = kSpectralTimeStep);

/// Options of the 2012 spectral arc length (the paper's "K value of 1000", 20 Hz cut-off).
struct SalOptions {
  int padded_length =
      1000;              ///< zero-pad to this many samples (or to the profile's length if longer)
  double cutoff = 20.0;  ///< Hz
};

/// Spectral arc length (2012) of a uniformly sampled speed profile v (step dt):
///   V(k) = |DFT_nfft(v)(k)|, nfft = max(padded_length, n), V̂_k = V(k)/V(0),
///   K_c = round(cutoff · nfft · dt) (bins below the cut-off; 200 at 1000 samples, 0.01 s, 20 Hz),
///   SAL = −Σ_{k=1}^{K_c−1} √((1/(K_c−1))² + (V̂_k − V̂_{k−1})²).
/// SAL ≤ −1 (a flat spectrum gives −1); smoother is closer to 0. Invariant to the scale of v.
/// @throws InputError for an empty or non-finite profile, a profile whose sum is 0 (no motion),
/// dt ≤ 0, or a cut-off giving K_c < 2 or above the Nyquist bin.
double spectral_arc_length(const std::vector<double>& speed,
                           double dt,
                           const SalOptions& options = {});

/// Options of SPARC (2015), defaults of the reference implementation.
struct SparcOptions {
  int pad_level = 4;                  ///< nfft = 2^(ceil(log2 n) + pad_level)
  double cutoff = 10.0;               ///< Hz, upper bound of the adaptive cut-off
  double amplitude_threshold = 0.05;  ///< of the normalised magnitude
};

/// SPARC (Balasubramanian et al. 2015) of a uniformly sampled speed profile, as the reference
/// implementation computes it: M(f) = |FFT_nfft(v)|, M̂ = M / max M, keep the bins f_k = k/(nfft·dt)
/// ≤ cutoff, then the range from the first to the last bin with M̂ ≥ amplitude_threshold
/// (adaptive cut-off f_c), and
///   SPARC = −Σ √((Δf / (f_c − f_first))² + ΔM̂²)
/// over that range (f_first is 0 unless the DC bin is below the threshold). 0 if the range holds
/// one bin. The reference gives −1.41403 for exp(−5t²), t ∈ [−1, 1) at 100 Hz.
/// @throws InputError for an empty, non-finite or all-zero profile, dt ≤ 0, or bad options.
double sparc(const std::vector<double>& speed, double dt, const SparcOptions& options = {});

/// In-place iterative radix-2 FFT, X_k = Σ_j x_j e^{−2πi jk/n}. Twiddles are computed from their
/// exact angles (no recurrence), so the error stays near machine precision up to n ~ 1e5.
/// @throws InputError if the size is not a power of two (1 is accepted).
void fft_radix2(std::vector<std::complex<double>>& data);

/// |X_k| for k = 0..num_bins−1 of the DFT of `signal` zero-padded to `nfft` samples, computed
/// directly in O(n · num_bins) (n = signal length): any nfft, exact bins of a 1000-point DFT.
/// @throws InputError if nfft < signal length or num_bins is not in [1, nfft].
std::vector<double> dft_magnitudes(const std::vector<double>& signal, int nfft, int num_bins);

}  // namespace reachcast
